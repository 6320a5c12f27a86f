// Frame slider, number, play/pause with a rate, step buttons. A view: it shows the frame
// it is given and emits what the user asks for.
#pragma once

#include <QWidget>

class QSlider;
class QSpinBox;
class QDoubleSpinBox;
class QToolButton;
class QLabel;

namespace camloc::widgets {

class Timeline : public QWidget {
  Q_OBJECT

 public:
  explicit Timeline(QWidget* parent = nullptr);
  void SetFrameCount(int count);
  void SetFrame(int index);  // does not emit FrameRequested
  void SetPlaying(bool playing);
  void SetTimeLabel(const QString& text);
  // Frames to mark on the slider (annotations, worst frames).
  void SetMarks(const std::vector<int>& frames);
  const std::vector<int>& marks() const { return marks_; }
  int frame() const;
  double rate_hz() const;

 Q_SIGNALS:
  void FrameRequested(int index);
  void PlayToggled(bool play);
  void RateChanged(double hz);
  void JumpToWorstRequested();

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QSlider* slider_;
  QSpinBox* spin_;
  QDoubleSpinBox* rate_;
  QToolButton* play_;
  QLabel* time_;
  std::vector<int> marks_;
  int count_ = 0;
};

}  // namespace camloc::widgets
