#include "widgets/timeline.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QToolButton>

namespace camloc::widgets {

Timeline::Timeline(QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(6, 2, 6, 2);
  auto* prev = new QToolButton(this);
  prev->setIcon(style()->standardIcon(QStyle::SP_MediaSeekBackward));
  prev->setToolTip(tr("Previous frame (Left)"));
  play_ = new QToolButton(this);
  play_->setCheckable(true);
  play_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  play_->setToolTip(tr("Play / pause (Space)"));
  auto* next = new QToolButton(this);
  next->setIcon(style()->standardIcon(QStyle::SP_MediaSeekForward));
  next->setToolTip(tr("Next frame (Right)"));
  auto* worst = new QToolButton(this);
  worst->setText(tr("Worst"));
  worst->setToolTip(tr("Jump to the next-worst frame of the current estimate"));
  slider_ = new QSlider(Qt::Horizontal, this);
  spin_ = new QSpinBox(this);
  rate_ = new QDoubleSpinBox(this);
  rate_->setRange(0.5, 60);
  rate_->setValue(5);
  rate_->setSuffix(tr(" Hz"));
  time_ = new QLabel(this);
  time_->setMinimumWidth(110);
  row->addWidget(prev);
  row->addWidget(play_);
  row->addWidget(next);
  row->addWidget(slider_, 1);
  row->addWidget(spin_);
  row->addWidget(rate_);
  row->addWidget(worst);
  row->addWidget(time_);
  SetFrameCount(0);

  connect(slider_, &QSlider::valueChanged, this, [this](int v) { Q_EMIT FrameRequested(v); });
  connect(spin_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) { Q_EMIT FrameRequested(v); });
  connect(prev, &QToolButton::clicked, this, [this] { Q_EMIT FrameRequested(std::max(0, frame() - 1)); });
  connect(next, &QToolButton::clicked, this, [this] { Q_EMIT FrameRequested(std::min(count_ - 1, frame() + 1)); });
  connect(play_, &QToolButton::toggled, this, [this](bool on) { Q_EMIT PlayToggled(on); });
  connect(rate_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) { Q_EMIT RateChanged(v); });
  connect(worst, &QToolButton::clicked, this, [this] { Q_EMIT JumpToWorstRequested(); });
}

void Timeline::SetFrameCount(int count) {
  count_ = count;
  QSignalBlocker a(slider_), b(spin_);
  slider_->setRange(0, std::max(0, count - 1));
  spin_->setRange(0, std::max(0, count - 1));
  setEnabled(count > 0);
}

void Timeline::SetFrame(int index) {
  QSignalBlocker a(slider_), b(spin_);
  slider_->setValue(index);
  spin_->setValue(index);
}

void Timeline::SetPlaying(bool playing) {
  QSignalBlocker a(play_);
  play_->setChecked(playing);
  play_->setIcon(style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
}

void Timeline::SetTimeLabel(const QString& text) { time_->setText(text); }

void Timeline::SetMarks(const std::vector<int>& frames) {
  marks_ = frames;
  update();
}

int Timeline::frame() const { return spin_->value(); }
double Timeline::rate_hz() const { return rate_->value(); }

void Timeline::paintEvent(QPaintEvent* e) {
  QWidget::paintEvent(e);
  if (marks_.empty() || count_ <= 1) return;
  QPainter p(this);
  p.setPen(QPen(QColor(255, 170, 0), 2));
  const QRect g = slider_->geometry();
  for (int f : marks_) {
    const int x = g.x() + 8 + (g.width() - 16) * f / (count_ - 1);
    p.drawLine(x, g.bottom() - 3, x, g.bottom() + 1);
  }
}

}  // namespace camloc::widgets
