// The bar above the image panes: which pose is rendered, and how the overlay looks.
#pragma once

#include <QWidget>
#include <string>
#include <vector>

class QComboBox;
class QSlider;
class QSpinBox;
class QCheckBox;

namespace camloc::widgets {

struct ViewOptionsValues {
  std::string pose_name;  // one of the names given to SetPoseNames
  int overlay_mode = 0;   // 0 points, 1 blend, 2 checkerboard, 3 difference
  double alpha = 0.8;
  int point_size = 2;     // pixels (splat diameter)
  bool occlusion = true;
};

class ViewOptions : public QWidget {
  Q_OBJECT

 public:
  explicit ViewOptions(QWidget* parent = nullptr);
  // Keeps the current choice when it is still offered, else picks the first.
  void SetPoseNames(const std::vector<std::string>& names);
  void SelectPose(const std::string& name);
  ViewOptionsValues values() const;

 Q_SIGNALS:
  void Changed();

 private:
  QComboBox* pose_;
  QComboBox* mode_;
  QSlider* alpha_;
  QSpinBox* size_;
  QCheckBox* occlusion_;
};

}  // namespace camloc::widgets
