#include "widgets/map_view.h"

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIdTypeArray.h>
#include <vtkLine.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkImageData.h>
#include <vtkInteractorStyleTrackballCamera.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>

namespace camloc::widgets {

namespace {

constexpr int64_t kLodPoints = 400000;    // points drawn while the camera moves, at most
constexpr int64_t kLodMinPoints = 50000;   // ... and at least (maps larger than this)
constexpr double kLodSlowS = 0.10;         // a moving frame slower than this halves them
constexpr double kLodFastS = 0.03;         // one faster than this doubles them

// Every `stride`-th point with z <= max_z; `source` receives the map index of each vertex.
vtkSmartPointer<vtkPolyData> MakeCloudPolyData(const PointCloud& cloud, int64_t stride, double max_z,
                                               std::vector<uint32_t>* source) {
  source->clear();
  for (int64_t i = 0; i < static_cast<int64_t>(cloud.size()); i += stride)
    if (cloud.xyz[i].z() <= max_z) source->push_back(static_cast<uint32_t>(i));
  const int64_t n = static_cast<int64_t>(source->size());
  auto coords = vtkSmartPointer<vtkFloatArray>::New();
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(n);
  float* dst = coords->GetPointer(0);
  for (int64_t j = 0; j < n; ++j) {
    const auto& p = cloud.xyz[(*source)[j]];
    dst[3 * j] = p.x();
    dst[3 * j + 1] = p.y();
    dst[3 * j + 2] = p.z();
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(coords);
  // One vertex cell per point, built directly (no glyph filter: 10x faster for big maps).
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfTuples(n + 1);
  auto conn = vtkSmartPointer<vtkIdTypeArray>::New();
  conn->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    offsets->SetValue(i, i);
    conn->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  verts->SetData(offsets, conn);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetVerts(verts);
  return poly;
}

}  // namespace

struct MapView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkScalarBarActor> scalar_bar;
  vtkNew<vtkAxesActor> axes;
  vtkSmartPointer<vtkActor> grid;
  std::shared_ptr<const PointCloud> map;
  vtkSmartPointer<vtkActor> map_actor, lod_actor;
  vtkSmartPointer<vtkPolyData> map_poly, lod_poly;
  int64_t map_stride = 1, lod_stride = 1;
  std::vector<uint32_t> map_source, lod_source;  // map index of each vertex
  double clip_fraction = 1.0;                     // of the height range; 1 = show all
  Eigen::Vector3d focus{0, 0, 0};
  double point_size = 2.0;
  std::map<std::string, vtkSmartPointer<vtkActor>> actors;
  vtkNew<vtkCallbackCommand> start_cb, end_cb, click_cb, frame_start_cb, frame_end_cb;
  vtkNew<vtkPointPicker> picker;
  // Level of detail that adapts to the machine: the moving cloud's size follows the time
  // its frames take (software OpenGL on two cores differs from a desktop GPU by 100x).
  int64_t lod_budget = kLodPoints;
  double lod_max_z = std::numeric_limits<double>::infinity();
  ColorMode mode = ColorMode::kHeight;
  std::chrono::steady_clock::time_point frame_start;
  double last_lod_frame_s = 0;  // wall time of the last frame drawn with the moving cloud

  void ColorizePoly(vtkPolyData* poly, const std::vector<uint32_t>& src, ColorMode m) {
    const int64_t n = poly->GetNumberOfPoints();
    auto s = vtkSmartPointer<vtkFloatArray>::New();
    s->SetName("scalar");
    s->SetNumberOfTuples(n);
    for (int64_t j = 0; j < n; ++j) {
      const int64_t i = src[j];
      float v = 0;
      switch (m) {
        case ColorMode::kHeight: v = map->xyz[i].z(); break;
        case ColorMode::kIntensity: v = map->has_intensity() ? map->intensity[i] : 0.f; break;
        case ColorMode::kDistance: v = static_cast<float>((map->xyz[i].cast<double>() - focus).norm()); break;
      }
      s->SetValue(j, v);
    }
    poly->GetPointData()->SetScalars(s);
    poly->Modified();
  }

  // After a movement: fewer moving points when its frames were slow, more when fast.
  void AdaptLod() {
    if (!map || !lod_actor || map_poly == lod_poly || last_lod_frame_s <= 0) return;
    const int64_t n = static_cast<int64_t>(map->size());
    int64_t budget = lod_budget;
    if (last_lod_frame_s > kLodSlowS && budget > kLodMinPoints) budget = std::max(kLodMinPoints, budget / 2);
    else if (last_lod_frame_s < kLodFastS && budget < kLodPoints) budget = std::min(kLodPoints, budget * 2);
    last_lod_frame_s = 0;
    if (budget == lod_budget) return;
    lod_budget = budget;
    lod_stride = std::max<int64_t>(2, (n + budget - 1) / budget);
    lod_poly = MakeCloudPolyData(*map, lod_stride, lod_max_z, &lod_source);
    ColorizePoly(lod_poly, lod_source, mode);
    vtkPolyDataMapper::SafeDownCast(lod_actor->GetMapper())->SetInputData(lod_poly);
  }

  void Colorize(ColorMode m) {
    if (!map) return;
    mode = m;
    for (auto [poly, src] : {std::pair{map_poly, &map_source}, std::pair{lod_poly, &lod_source}})
      if (poly) ColorizePoly(poly, *src, m);
    // Range from the decimated copy, robust to outliers (2nd and 98th percentile).
    vtkFloatArray* s = vtkFloatArray::SafeDownCast(lod_poly->GetPointData()->GetScalars());
    std::vector<float> v(s->GetPointer(0), s->GetPointer(0) + s->GetNumberOfTuples());
    float lo = 0, hi = 1;
    if (!v.empty()) {
      std::nth_element(v.begin(), v.begin() + v.size() / 50, v.end());
      lo = v[v.size() / 50];
      std::nth_element(v.begin(), v.begin() + v.size() * 49 / 50, v.end());
      hi = v[v.size() * 49 / 50];
      if (hi <= lo) hi = lo + 1;
    }
    lut->SetRange(lo, hi);
    for (auto& a : {map_actor, lod_actor}) a->GetMapper()->SetScalarRange(lo, hi);
    const char* titles[] = {"height (m)", "intensity", "distance (m)"};
    scalar_bar->SetTitle(titles[static_cast<int>(m)]);
  }

  vtkSmartPointer<vtkActor> MakeCloudActor(vtkPolyData* poly) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(poly);
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUsePointData();
    mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetPointSize(point_size);
    actor->PickableOn();
    return actor;
  }

  void SetActor(const std::string& id, vtkSmartPointer<vtkActor> actor) {
    auto it = actors.find(id);
    if (it != actors.end()) renderer->RemoveActor(it->second);
    actors[id] = actor;
    renderer->AddActor(actor);
  }
};

MapView::MapView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.11, 0.12, 0.14);
  impl_->renderer->SetBackground2(0.22, 0.24, 0.28);
  impl_->renderer->GradientBackgroundOn();
  layout->addWidget(impl_->widget);

  impl_->lut->SetHueRange(0.667, 0.0);  // blue -> red
  impl_->lut->Build();
  impl_->scalar_bar->SetLookupTable(impl_->lut);
  impl_->scalar_bar->SetNumberOfLabels(5);
  impl_->scalar_bar->SetWidth(0.08);
  impl_->scalar_bar->SetHeight(0.45);
  impl_->scalar_bar->SetPosition(0.9, 0.05);
  impl_->scalar_bar->GetTitleTextProperty()->SetFontSize(12);
  impl_->scalar_bar->VisibilityOff();
  impl_->renderer->AddActor2D(impl_->scalar_bar);

  impl_->axes->SetTotalLength(2, 2, 2);
  impl_->axes->AxisLabelsOff();
  impl_->renderer->AddActor(impl_->axes);

  vtkNew<vtkInteractorStyleTrackballCamera> style;
  impl_->window->GetInteractor()->SetInteractorStyle(style);

  // Level of detail: the decimated cloud while the camera moves, the full one at rest.
  impl_->start_cb->SetClientData(impl_.get());
  impl_->start_cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    auto* d = static_cast<Impl*>(data);
    if (d->map_actor && d->map_stride != d->lod_stride) {
      d->map_actor->VisibilityOff();
      d->lod_actor->VisibilityOn();
    }
  });
  impl_->end_cb->SetClientData(impl_.get());
  impl_->end_cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    auto* d = static_cast<Impl*>(data);
    if (d->map_actor) {
      d->AdaptLod();
      d->map_actor->VisibilityOn();
      d->lod_actor->VisibilityOff();
      d->window->Render();
    }
  });
  impl_->window->GetInteractor()->AddObserver(vtkCommand::StartInteractionEvent, impl_->start_cb);
  impl_->window->GetInteractor()->AddObserver(vtkCommand::EndInteractionEvent, impl_->end_cb);
  // Frame times (wall clock, buffer swap included) of frames drawn with the moving cloud.
  impl_->frame_start_cb->SetClientData(impl_.get());
  impl_->frame_start_cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    static_cast<Impl*>(data)->frame_start = std::chrono::steady_clock::now();
  });
  impl_->frame_end_cb->SetClientData(impl_.get());
  impl_->frame_end_cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    auto* d = static_cast<Impl*>(data);
    if (d->lod_actor && d->lod_actor->GetVisibility() && d->map_poly != d->lod_poly)
      d->last_lod_frame_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - d->frame_start).count();
  });
  impl_->window->AddObserver(vtkCommand::StartEvent, impl_->frame_start_cb);
  impl_->window->AddObserver(vtkCommand::EndEvent, impl_->frame_end_cb);

  // Picking: a left double-click picks the nearest drawn map point.
  impl_->picker->SetTolerance(0.004);  // of the window diagonal: a few pixels
  impl_->click_cb->SetClientData(this);
  impl_->click_cb->SetCallback([](vtkObject* caller, unsigned long, void* data, void*) {
    auto* view = static_cast<MapView*>(data);
    auto* iren = static_cast<vtkRenderWindowInteractor*>(caller);
    if (iren->GetRepeatCount() < 1) return;
    const int* pos = iren->GetEventPosition();  // VTK display coordinates, origin bottom left
    const int h = view->impl_->window->GetSize()[1];
    const double ratio = view->devicePixelRatioF();
    const int qx = static_cast<int>(pos[0] / ratio), qy = static_cast<int>((h - 1 - pos[1]) / ratio);
    if (auto index = view->PickPoint(qx, qy)) {
      const auto& p = view->impl_->map->xyz[static_cast<size_t>(*index)];
      Q_EMIT view->PointPicked(p.cast<double>(), *index);
    }
  });
  impl_->window->GetInteractor()->AddObserver(vtkCommand::LeftButtonPressEvent, impl_->click_cb, 1.0);

  setMinimumSize(320, 240);
}

MapView::~MapView() = default;

std::optional<int64_t> MapView::PickPoint(int x, int y) {
  if (!impl_->map_actor || !impl_->map || !impl_->map_actor->GetVisibility()) return std::nullopt;
  const double ratio = devicePixelRatioF();
  const int h = impl_->window->GetSize()[1];
  const double dx = x * ratio, dy = h - 1 - y * ratio;
  impl_->picker->InitializePickList();
  impl_->picker->AddPickList(impl_->map_actor);
  impl_->picker->PickFromListOn();
  if (!impl_->picker->Pick(dx, dy, 0, impl_->renderer)) return std::nullopt;
  const vtkIdType id = impl_->picker->GetPointId();
  if (id < 0 || static_cast<size_t>(id) >= impl_->map_source.size()) return std::nullopt;
  return static_cast<int64_t>(impl_->map_source[static_cast<size_t>(id)]);
}

void MapView::SetMap(std::shared_ptr<const PointCloud> map_world) {
  ClearMap();
  if (!map_world || map_world->empty()) return;
  impl_->map = std::move(map_world);
  const int64_t n = static_cast<int64_t>(impl_->map->size());
  impl_->map_stride = 1;
  impl_->lod_stride = std::max<int64_t>(1, (n + impl_->lod_budget - 1) / impl_->lod_budget);
  Eigen::Vector3f lo, hi;
  impl_->map->Bounds(&lo, &hi);
  const double max_z = impl_->clip_fraction >= 1.0 ? std::numeric_limits<double>::infinity()
                                                    : lo.z() + impl_->clip_fraction * (hi.z() - lo.z());
  impl_->lod_max_z = max_z;
  impl_->map_poly = MakeCloudPolyData(*impl_->map, impl_->map_stride, max_z, &impl_->map_source);
  if (impl_->lod_stride == 1) {
    impl_->lod_poly = impl_->map_poly;
    impl_->lod_source = impl_->map_source;
  } else {
    impl_->lod_poly = MakeCloudPolyData(*impl_->map, impl_->lod_stride, max_z, &impl_->lod_source);
  }
  impl_->map_actor = impl_->MakeCloudActor(impl_->map_poly);
  impl_->lod_actor = impl_->MakeCloudActor(impl_->lod_poly);
  impl_->lod_actor->VisibilityOff();
  impl_->lod_actor->PickableOff();
  impl_->renderer->AddActor(impl_->map_actor);
  impl_->renderer->AddActor(impl_->lod_actor);
  impl_->scalar_bar->VisibilityOn();
  impl_->Colorize(color_mode_);
  SetGridVisible(impl_->grid != nullptr);
  ResetView();
}

void MapView::SetHeightClip(double fraction) {
  impl_->clip_fraction = fraction;
  if (!impl_->map) return;
  auto map = impl_->map;
  auto* cam = impl_->renderer->GetActiveCamera();
  double pos[3], focal[3], up[3];
  cam->GetPosition(pos);
  cam->GetFocalPoint(focal);
  cam->GetViewUp(up);
  SetMap(map);  // rebuilds the actors; keep the user's view
  cam->SetPosition(pos);
  cam->SetFocalPoint(focal);
  cam->SetViewUp(up);
  Render();
}

void MapView::ClearMap() {
  if (impl_->map_actor) impl_->renderer->RemoveActor(impl_->map_actor);
  if (impl_->lod_actor) impl_->renderer->RemoveActor(impl_->lod_actor);
  impl_->map_actor = impl_->lod_actor = nullptr;
  impl_->map_poly = impl_->lod_poly = nullptr;
  impl_->map.reset();
  impl_->scalar_bar->VisibilityOff();
}

void MapView::SetColorMode(ColorMode mode) {
  color_mode_ = mode;
  impl_->Colorize(mode);
  Render();
}

void MapView::SetPointSize(double pixels) {
  impl_->point_size = pixels;
  for (auto& a : {impl_->map_actor, impl_->lod_actor})
    if (a) a->GetProperty()->SetPointSize(pixels);
  Render();
}

void MapView::SetFocusPosition(const Eigen::Vector3d& p) {
  impl_->focus = p;
  if (color_mode_ == ColorMode::kDistance) impl_->Colorize(color_mode_);
}

void MapView::SetFrustum(const std::string& id, const PinholeCamera& cam, const Pose& world_from_camera,
                         const QColor& color, double depth_m, double line_width) {
  // Apex and the four image corners at depth_m, plus a small "up" tick on the top edge.
  std::vector<Eigen::Vector3d> c;
  c.push_back(world_from_camera.translation());
  const double w = cam.width - 0.5, h = cam.height - 0.5;
  for (auto uv : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w, -0.5), Eigen::Vector2d(w, h),
                  Eigen::Vector2d(-0.5, h)})
    c.push_back(world_from_camera * cam.Unproject(uv, depth_m));
  c.push_back(world_from_camera * cam.Unproject({cam.width / 2.0, -0.25 * cam.height}, depth_m));
  vtkNew<vtkPoints> pts;
  for (auto& p : c) pts->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkCellArray> lines;
  const int edges[][2] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {2, 3}, {3, 4}, {4, 1}, {1, 5}, {5, 2}};
  for (auto& e : edges) {
    vtkIdType ids[2] = {e[0], e[1]};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color.redF(), color.greenF(), color.blueF());
  actor->GetProperty()->SetLineWidth(line_width);
  actor->PickableOff();
  impl_->SetActor(id, actor);
}

void MapView::SetTrajectory(const std::string& id, const std::vector<Eigen::Vector3d>& positions,
                            const QColor& color, const std::vector<double>& errors, double error_scale) {
  if (positions.size() < 2) {
    Remove(id);
    return;
  }
  vtkNew<vtkPoints> pts;
  for (auto& p : positions) pts->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkCellArray> lines;
  for (vtkIdType i = 0; i + 1 < static_cast<vtkIdType>(positions.size()); ++i) {
    vtkIdType ids[2] = {i, i + 1};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  if (errors.size() == positions.size()) {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    for (double e : errors) {
      const double s = std::clamp(e / error_scale, 0.0, 1.0);
      const unsigned char px[3] = {static_cast<unsigned char>(255 * std::min(1.0, 2 * s)),
                                   static_cast<unsigned char>(255 * std::min(1.0, 2 * (1 - s))), 40};
      rgb->InsertNextTypedTuple(px);
    }
    poly->GetPointData()->SetScalars(rgb);
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color.redF(), color.greenF(), color.blueF());
  actor->GetProperty()->SetLineWidth(3);
  actor->PickableOff();
  impl_->SetActor(id, actor);
}

void MapView::SetMarker(const std::string& id, const Eigen::Vector3d& p, const QColor& color, double r) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(p.x(), p.y(), p.z());
  sphere->SetRadius(r);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color.redF(), color.greenF(), color.blueF());
  actor->PickableOff();
  impl_->SetActor(id, actor);
}

void MapView::Remove(const std::string& id) {
  auto it = impl_->actors.find(id);
  if (it == impl_->actors.end()) return;
  impl_->renderer->RemoveActor(it->second);
  impl_->actors.erase(it);
}

void MapView::RemovePrefix(const std::string& prefix) {
  for (auto it = impl_->actors.begin(); it != impl_->actors.end();) {
    if (it->first.rfind(prefix, 0) == 0) {
      impl_->renderer->RemoveActor(it->second);
      it = impl_->actors.erase(it);
    } else {
      ++it;
    }
  }
}

bool MapView::Has(const std::string& id) const { return impl_->actors.count(id) > 0; }

std::vector<std::string> MapView::Ids() const {
  std::vector<std::string> ids;
  for (auto& [k, v] : impl_->actors) ids.push_back(k);
  return ids;
}

void MapView::SetGridVisible(bool on) {
  if (impl_->grid) {
    impl_->renderer->RemoveActor(impl_->grid);
    impl_->grid = nullptr;
  }
  if (!on) return;
  Eigen::Vector3f lo(-20, -20, 0), hi(20, 20, 0);
  if (impl_->map) impl_->map->Bounds(&lo, &hi);
  const double step = 5.0;
  const double x0 = std::floor(lo.x() / step) * step, x1 = std::ceil(hi.x() / step) * step;
  const double y0 = std::floor(lo.y() / step) * step, y1 = std::ceil(hi.y() / step) * step;
  const double z = impl_->map ? lo.z() : 0.0;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  auto add = [&](double ax, double ay, double bx, double by) {
    vtkIdType ids[2] = {pts->InsertNextPoint(ax, ay, z), pts->InsertNextPoint(bx, by, z)};
    lines->InsertNextCell(2, ids);
  };
  for (double x = x0; x <= x1 + 1e-9; x += step) add(x, y0, x, y1);
  for (double y = y0; y <= y1 + 1e-9; y += step) add(x0, y, x1, y);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  impl_->grid = vtkSmartPointer<vtkActor>::New();
  impl_->grid->SetMapper(mapper);
  impl_->grid->GetProperty()->SetColor(0.35, 0.37, 0.4);
  impl_->grid->PickableOff();
  impl_->renderer->AddActor(impl_->grid);
}

void MapView::SetAxesVisible(bool on) { impl_->axes->SetVisibility(on); }

void MapView::Orbit(double degrees) {
  auto* cam = impl_->renderer->GetActiveCamera();
  cam->Azimuth(degrees);
  impl_->renderer->ResetCameraClippingRange();
}

void MapView::SetInteracting(bool interacting) {
  if (!impl_->map_actor) return;
  if (!interacting) impl_->AdaptLod();  // as when the mouse lets go
  const bool lod = interacting && impl_->map_stride != impl_->lod_stride;
  impl_->map_actor->SetVisibility(!lod);
  impl_->lod_actor->SetVisibility(lod);
}

void MapView::ResetView() {
  auto* cam = impl_->renderer->GetActiveCamera();
  if (impl_->map) {
    Eigen::Vector3f lo, hi;
    impl_->map->Bounds(&lo, &hi);
    const Eigen::Vector3f c = 0.5f * (lo + hi);
    const float extent = (hi - lo).head<2>().norm();
    cam->SetFocalPoint(c.x(), c.y(), c.z());
    cam->SetPosition(c.x() - 0.35 * extent, c.y() - 0.55 * extent, c.z() + 0.6 * extent);
    cam->SetViewUp(0, 0, 1);
  }
  impl_->renderer->ResetCameraClippingRange();
  if (!impl_->map) impl_->renderer->ResetCamera();
  Render();
}

void MapView::LookFrom(const Pose& world_from_camera) {
  auto* cam = impl_->renderer->GetActiveCamera();
  const Eigen::Vector3d c = world_from_camera.translation();
  Eigen::Vector3d fwd = world_from_camera.rotation() * Eigen::Vector3d::UnitZ();
  fwd.z() = 0;
  if (fwd.norm() < 1e-6) fwd = Eigen::Vector3d::UnitX();
  fwd.normalize();
  const Eigen::Vector3d eye = c - 8.0 * fwd + Eigen::Vector3d(0, 0, 5.0);
  const Eigen::Vector3d at = c + 6.0 * fwd;
  cam->SetPosition(eye.x(), eye.y(), eye.z());
  cam->SetFocalPoint(at.x(), at.y(), at.z());
  cam->SetViewUp(0, 0, 1);
  impl_->renderer->ResetCameraClippingRange();
}

int64_t MapView::map_points_shown() const {
  return impl_->map_poly ? impl_->map_poly->GetNumberOfPoints() : 0;
}
int64_t MapView::lod_points_shown() const {
  return impl_->lod_poly ? impl_->lod_poly->GetNumberOfPoints() : 0;
}

void MapView::Render() {
  impl_->renderer->ResetCameraClippingRange();
  impl_->window->Render();
  impl_->widget->update();
}

QImage MapView::Grab() {
  Render();
  vtkNew<vtkWindowToImageFilter> filter;
  filter->SetInput(impl_->window);
  filter->SetInputBufferTypeToRGB();
  filter->ReadFrontBufferOff();
  filter->Update();
  vtkImageData* img = filter->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  if (dims[0] <= 0 || dims[1] <= 0) return {};
  QImage out(dims[0], dims[1], QImage::Format_RGB888);
  const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y)  // VTK rows start at the bottom
    std::copy(src + static_cast<size_t>(dims[1] - 1 - y) * dims[0] * 3,
              src + static_cast<size_t>(dims[1] - y) * dims[0] * 3, out.scanLine(y));
  return out;
}

}  // namespace camloc::widgets
