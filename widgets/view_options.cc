#include "widgets/view_options.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>

namespace camloc::widgets {

ViewOptions::ViewOptions(QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(6, 2, 6, 2);
  pose_ = new QComboBox(this);
  pose_->setMinimumContentsLength(18);
  pose_->setToolTip(tr("Pose at which the map is rendered in the depth and overlay panes"));
  mode_ = new QComboBox(this);
  mode_->addItems({tr("points"), tr("blend"), tr("checkerboard"), tr("difference")});
  alpha_ = new QSlider(Qt::Horizontal, this);
  alpha_->setRange(0, 100);
  alpha_->setValue(80);
  alpha_->setMaximumWidth(120);
  size_ = new QSpinBox(this);
  size_->setRange(1, 9);
  size_->setValue(2);
  size_->setSuffix(tr(" px"));
  occlusion_ = new QCheckBox(tr("occlusion filter"), this);
  occlusion_->setChecked(true);
  row->addWidget(new QLabel(tr("Render at:"), this));
  row->addWidget(pose_);
  row->addSpacing(12);
  row->addWidget(new QLabel(tr("Overlay:"), this));
  row->addWidget(mode_);
  row->addWidget(new QLabel(tr("alpha"), this));
  row->addWidget(alpha_);
  row->addWidget(new QLabel(tr("point size"), this));
  row->addWidget(size_);
  row->addWidget(occlusion_);
  row->addStretch(1);
  auto changed = [this] { Q_EMIT Changed(); };
  connect(pose_, qOverload<int>(&QComboBox::currentIndexChanged), this, changed);
  connect(mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, changed);
  connect(alpha_, &QSlider::valueChanged, this, changed);
  connect(size_, qOverload<int>(&QSpinBox::valueChanged), this, changed);
  connect(occlusion_, &QCheckBox::toggled, this, changed);
}

void ViewOptions::SetPoseNames(const std::vector<std::string>& names) {
  const QString current = pose_->currentText();
  QSignalBlocker block(pose_);
  pose_->clear();
  for (const auto& n : names) pose_->addItem(QString::fromStdString(n));
  const int i = pose_->findText(current);
  pose_->setCurrentIndex(i >= 0 ? i : 0);
  if (pose_->currentText() != current) Q_EMIT Changed();
}

void ViewOptions::SelectPose(const std::string& name) {
  const int i = pose_->findText(QString::fromStdString(name));
  if (i >= 0) pose_->setCurrentIndex(i);
}

ViewOptionsValues ViewOptions::values() const {
  ViewOptionsValues v;
  v.pose_name = pose_->currentText().toStdString();
  v.overlay_mode = mode_->currentIndex();
  v.alpha = alpha_->value() / 100.0;
  v.point_size = size_->value();
  v.occlusion = occlusion_->isChecked();
  return v;
}

}  // namespace camloc::widgets
