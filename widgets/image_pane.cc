#include "widgets/image_pane.h"

#include <QMouseEvent>
#include <QPainter>
#include <opencv2/imgproc.hpp>

namespace camloc::widgets {

QImage ToQImage(const cv::Mat& m) {
  if (m.empty()) return {};
  cv::Mat rgb;
  if (m.type() == CV_8UC3) {
    cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  } else if (m.type() == CV_8UC1) {
    cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB);
  } else if (m.type() == CV_8UC4) {
    cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB);
  } else {
    return {};
  }
  QImage out(rgb.cols, rgb.rows, QImage::Format_RGB888);
  for (int y = 0; y < rgb.rows; ++y) std::memcpy(out.scanLine(y), rgb.ptr(y), rgb.cols * 3);
  return out;
}

ImagePane::ImagePane(const QString& title, QWidget* parent) : QWidget(parent), title_(title) {
  setMouseTracking(true);
  setMinimumSize(160, 120);
  setAutoFillBackground(false);
}

void ImagePane::SetImage(const QImage& image) {
  image_ = image;
  update();
}

void ImagePane::SetCaption(const QString& caption) {
  caption_ = caption;
  update();
}

void ImagePane::Clear() {
  image_ = QImage();
  caption_.clear();
  update();
}

QRect ImagePane::ImageRect() const {
  const int top = 22;
  const QRect area(0, top, width(), height() - top);
  if (image_.isNull() || area.width() <= 0 || area.height() <= 0) return {};
  QSize s = image_.size();
  s.scale(area.size(), Qt::KeepAspectRatio);
  return QRect(area.x() + (area.width() - s.width()) / 2, area.y() + (area.height() - s.height()) / 2,
               s.width(), s.height());
}

void ImagePane::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(28, 30, 34));
  p.setPen(QColor(220, 220, 220));
  QString head = title_;
  if (!caption_.isEmpty()) head += "  —  " + caption_;
  p.drawText(QRect(6, 0, width() - 12, 22), Qt::AlignVCenter | Qt::AlignLeft, head);
  if (image_.isNull()) {
    p.setPen(QColor(130, 130, 130));
    p.drawText(rect(), Qt::AlignCenter, tr("no image"));
    return;
  }
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  const QRect r = ImageRect();
  p.drawImage(r, image_);
  p.setRenderHint(QPainter::Antialiasing);
  for (const ImageMarker& m : markers_) {
    // Pixel centres are at integer coordinates: pixel (0, 0) covers [-0.5, 0.5).
    const QPointF at(r.x() + (m.xy.x() + 0.5) * r.width() / image_.width(),
                     r.y() + (m.xy.y() + 0.5) * r.height() / image_.height());
    p.setPen(QPen(QColor(0, 0, 0), 4));
    p.drawEllipse(at, 7, 7);
    p.setPen(QPen(m.color, 2));
    p.drawEllipse(at, 7, 7);
    p.drawLine(at + QPointF(-11, 0), at + QPointF(-4, 0));
    p.drawLine(at + QPointF(4, 0), at + QPointF(11, 0));
    p.drawLine(at + QPointF(0, -11), at + QPointF(0, -4));
    p.drawLine(at + QPointF(0, 4), at + QPointF(0, 11));
    if (!m.label.isEmpty()) p.drawText(at + QPointF(10, -10), m.label);
  }
}

void ImagePane::SetMarkers(const std::vector<ImageMarker>& markers) {
  markers_ = markers;
  update();
}

void ImagePane::mouseMoveEvent(QMouseEvent* e) {
  const QRect r = ImageRect();
  if (r.isEmpty() || !r.contains(e->pos())) {
    Q_EMIT PixelHovered(-1, -1);
    return;
  }
  const int x = (e->pos().x() - r.x()) * image_.width() / r.width();
  const int y = (e->pos().y() - r.y()) * image_.height() / r.height();
  Q_EMIT PixelHovered(x, y);
}

void ImagePane::leaveEvent(QEvent*) { Q_EMIT PixelHovered(-1, -1); }

}  // namespace camloc::widgets
