// Shows one image (RGB, depth preview, overlay) scaled to fit, with a title line.
#pragma once

#include <QImage>
#include <QString>
#include <QColor>
#include <QPointF>
#include <QWidget>
#include <vector>
#include <opencv2/core.hpp>

namespace camloc::widgets {

// 8-bit BGR or grey cv::Mat -> QImage (deep copy).
QImage ToQImage(const cv::Mat& bgr_or_gray);

// A mark drawn over the image (a picked map point), in image pixel coordinates.
struct ImageMarker {
  QPointF xy;
  QColor color;
  QString label;
};

class ImagePane : public QWidget {
  Q_OBJECT

 public:
  explicit ImagePane(const QString& title, QWidget* parent = nullptr);
  void SetImage(const QImage& image);
  void SetImage(const cv::Mat& bgr_or_gray) { SetImage(ToQImage(bgr_or_gray)); }
  void SetCaption(const QString& caption);
  void Clear();
  void SetMarkers(const std::vector<ImageMarker>& markers);
  const std::vector<ImageMarker>& markers() const { return markers_; }
  const QImage& image() const { return image_; }
  QString title() const { return title_; }

 Q_SIGNALS:
  // Mouse over image pixel (x, y) in image coordinates; (-1, -1) when it leaves.
  void PixelHovered(int x, int y);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void leaveEvent(QEvent*) override;
  QSize sizeHint() const override { return {400, 300}; }

 private:
  QRect ImageRect() const;
  QString title_, caption_;
  QImage image_;
  std::vector<ImageMarker> markers_;
};

}  // namespace camloc::widgets
