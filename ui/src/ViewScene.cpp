#include "dor/ui/ViewScene.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include "dor/core/Evaluation.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/GroundTruth.hpp"

namespace dor::ui {

const char* viewTitle(ViewKind kind) {
  switch (kind) {
    case ViewKind::A:
      return "Cloud A";
    case ViewKind::B:
      return "Cloud B (in A's frame)";
    case ViewKind::Clusters:
      return "Clusters (A and B)";
    case ViewKind::Removed:
      return "Removed objects";
  }
  return "?";
}

const char* viewFileName(ViewKind kind) {
  switch (kind) {
    case ViewKind::A:
      return "a";
    case ViewKind::B:
      return "b";
    case ViewKind::Clusters:
      return "clusters";
    case ViewKind::Removed:
      return "removed";
  }
  return "?";
}

bool viewHasColourModes(ViewKind kind) {
  return kind == ViewKind::A || kind == ViewKind::B;
}

std::unordered_map<int, int> clusterColourIds(const dor::PipelineResult& result) {
  std::unordered_map<int, int> frameOf, ids;
  for (const auto& c : result.clusters) frameOf[c.id] = c.frame;
  for (const auto& c : result.clusters) {
    const auto partner = frameOf.find(c.match);
    ids[c.id] = c.frame == 1 && partner != frameOf.end() && partner->second == 0 ? c.match : c.id;
  }
  return ids;
}

AutoRanges autoRanges(const dor::FramePair& pair) {
  std::vector<float> z, intensity;
  z.reserve(pair.a.size());
  intensity.reserve(pair.a.size());
  for (const auto& p : *pair.a.cloud) {
    z.push_back(p.z);
    intensity.push_back(p.intensity);
  }
  AutoRanges r{percentileRange(std::move(z)), percentileRange(std::move(intensity))};
  if (!pair.a.has_intensity) r.intensity = {0, 1, true};
  return r;
}

namespace {

constexpr Rgb kGroundGrey = {85, 85, 90};
constexpr Rgb kWhite = {255, 255, 255};

bool finite(const dor::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

double unit(double v, const ValueRange& r) {
  return (v - r.lo) / (r.hi - r.lo);
}

std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

std::string fixed(double v, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << v;
  return out.str();
}

// Points with a colour each, gathered before they go into VTK arrays in one copy.
struct PointBuffer {
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
  std::vector<PointRef> refs;

  void reserve(std::size_t n) {
    xyz.reserve(3 * n);
    rgb.reserve(3 * n);
    refs.reserve(n);
  }
  void add(const dor::Point& p, const Rgb& c, PointRef ref) {
    xyz.insert(xyz.end(), {p.x, p.y, p.z});
    rgb.insert(rgb.end(), c.begin(), c.end());
    refs.push_back(ref);
  }
  std::size_t size() const { return refs.size(); }
};

void setVertices(vtkPolyData* poly, vtkIdType n) {
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i) {
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
  poly->SetVerts(verts);
}

void fill(vtkPolyData* poly, const PointBuffer& buffer) {
  const auto n = static_cast<vtkIdType>(buffer.size());
  vtkNew<vtkFloatArray> coords;
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(n);
  if (n) std::memcpy(coords->GetPointer(0), buffer.xyz.data(), buffer.xyz.size() * sizeof(float));
  vtkNew<vtkPoints> points;
  points->SetData(coords);
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("rgb");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(n);
  if (n) std::memcpy(colours->GetPointer(0), buffer.rgb.data(), buffer.rgb.size());
  poly->Initialize();
  poly->SetPoints(points);
  setVertices(poly, n);
  poly->GetPointData()->SetScalars(colours);
}

// Line segments, one colour each: boxes and markers.
struct BoxBuffer {
  std::vector<float> xyz;         // two points per segment
  std::vector<std::uint8_t> rgb;  // per segment
  void line(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Rgb& c) {
    xyz.insert(xyz.end(), {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()});
    rgb.insert(rgb.end(), c.begin(), c.end());
  }
  // An axis-aligned box.
  void add(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Rgb& c) {
    auto corner = [&](int k) {
      return Eigen::Vector3f(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    };
    static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                          {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (const auto& e : kEdges) line(corner(e[0]), corner(e[1]), c);
  }
  bool empty() const { return xyz.empty(); }
};

void fill(vtkPolyData* poly, const BoxBuffer& lines) {
  const auto n = static_cast<vtkIdType>(lines.xyz.size() / 3);
  vtkNew<vtkFloatArray> coords;
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(n);
  if (n) std::memcpy(coords->GetPointer(0), lines.xyz.data(), lines.xyz.size() * sizeof(float));
  vtkNew<vtkPoints> points;
  points->SetData(coords);
  vtkNew<vtkCellArray> cells;
  for (vtkIdType k = 0; k + 1 < n; k += 2) {
    const vtkIdType ids[2] = {k, k + 1};
    cells->InsertNextCell(2, ids);
  }
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(n / 2);
  if (!lines.rgb.empty()) std::memcpy(colours->GetPointer(0), lines.rgb.data(), lines.rgb.size());
  poly->Initialize();
  poly->SetPoints(points);
  poly->SetLines(cells);
  poly->GetCellData()->SetScalars(colours);
}

struct Layer {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  Layer() {
    mapper->SetInputData(poly);
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff();
  }
};

// A 2D legend in the bottom-left corner: swatches or a colour bar, with text, in pixels.
struct Legend {
  vtkNew<vtkPolyData> shapes;
  vtkNew<vtkPolyDataMapper2D> mapper;
  vtkNew<vtkActor2D> actor;
  std::vector<vtkSmartPointer<vtkTextActor>> texts;
  vtkRenderer* renderer = nullptr;

  explicit Legend(vtkRenderer* r) : renderer(r) {
    mapper->SetInputData(shapes);
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUseCellData();
    actor->SetMapper(mapper);
    renderer->AddActor2D(actor);
  }
  ~Legend() {
    renderer->RemoveActor2D(actor);
    for (auto& t : texts) renderer->RemoveActor2D(t);
  }

  struct Builder {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkUnsignedCharArray> colours;
    Builder() { colours->SetNumberOfComponents(3); }
    void quad(double x0, double y0, double x1, double y1, const Rgb& c) {
      const vtkIdType base = points->GetNumberOfPoints();
      points->InsertNextPoint(x0, y0, 0);
      points->InsertNextPoint(x1, y0, 0);
      points->InsertNextPoint(x1, y1, 0);
      points->InsertNextPoint(x0, y1, 0);
      const vtkIdType ids[4] = {base, base + 1, base + 2, base + 3};
      quads->InsertNextCell(4, ids);
      colours->InsertNextTuple3(c[0], c[1], c[2]);
    }
  };

  void text(const std::string& s, double x, double y, int size, const Rgb& c = kWhite, bool bold = false) {
    vtkNew<vtkTextActor> t;
    t->SetInput(s.c_str());
    // Viewport pixels: the views of the grid share one window.
    t->GetPositionCoordinate()->SetCoordinateSystemToViewport();
    t->GetPositionCoordinate()->SetValue(x, y);
    auto* p = t->GetTextProperty();
    p->SetFontSize(size);
    p->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    p->SetBold(bold);
    p->SetBackgroundColor(0, 0, 0);
    p->SetBackgroundOpacity(0.55);
    p->SetVerticalJustificationToBottom();
    renderer->AddActor2D(t);
    texts.emplace_back(t);
  }

  void clear() {
    for (auto& t : texts) renderer->RemoveActor2D(t);
    texts.clear();
    shapes->Initialize();
  }

  // Entries from the bottom up: the first is drawn lowest.
  void swatches(const std::vector<std::pair<Rgb, std::string>>& entries, int size) {
    clear();
    Builder b;
    const double line = size * 1.5, margin = size * 0.7;
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const double y = margin + line * static_cast<double>(entries.size() - 1 - k);
      b.quad(margin, y + 0.15 * size, margin + size, y + 1.05 * size, entries[k].first);
      text(entries[k].second, margin + 1.5 * size, y, size);
    }
    shapes->SetPoints(b.points);
    shapes->SetPolys(b.quads);
    shapes->GetCellData()->SetScalars(b.colours);
  }

  void colourBar(Rgb (*map)(double), const std::string& title, const ValueRange& range, int decimals,
                 int size) {
    clear();
    Builder b;
    const double margin = size * 0.7, width = size * 14, height = size * 0.9;
    const double y0 = margin + size * 1.3;
    constexpr int steps = 48;
    for (int k = 0; k < steps; ++k) {
      const double t0 = static_cast<double>(k) / steps, t1 = static_cast<double>(k + 1) / steps;
      b.quad(margin + t0 * width, y0, margin + t1 * width, y0 + height, map((t0 + t1) / 2));
    }
    shapes->SetPoints(b.points);
    shapes->SetPolys(b.quads);
    shapes->GetCellData()->SetScalars(b.colours);
    text(fixed(range.lo, decimals), margin, margin, size);
    const std::string hi = fixed(range.hi, decimals);
    text(hi, margin + width - 0.6 * size * static_cast<double>(hi.size()), margin, size);
    text(title + (range.automatic ? " (auto)" : ""), margin, y0 + height + 0.3 * size, size);
  }
};

}  // namespace

struct ViewScene::Impl {
  vtkRenderer* renderer;
  Layer points, emphasis, highlight, boxes, highlightBox, marker;
  Legend legend;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkPointPicker> picker;
  std::vector<PointRef> refs;

  explicit Impl(vtkRenderer* r) : renderer(r), legend(r) {
    renderer->AddActor(points.actor);
    renderer->AddActor(emphasis.actor);
    renderer->AddActor(marker.actor);
    renderer->AddActor(boxes.actor);
    renderer->AddActor(highlight.actor);
    renderer->AddActor(highlightBox.actor);
    boxes.mapper->SetScalarModeToUseCellData();
    highlightBox.mapper->SetScalarModeToUseCellData();
    marker.mapper->SetScalarModeToUseCellData();
    marker.actor->GetProperty()->SetLineWidth(2);
    boxes.actor->GetProperty()->SetLineWidth(3);
    highlightBox.actor->GetProperty()->SetLineWidth(3);
    for (auto* l : {&emphasis, &highlight, &boxes, &highlightBox, &marker}) l->actor->PickableOff();
    title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title->SetPosition(0.012, 0.985);
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->GetTextProperty()->SetBold(true);
    title->GetTextProperty()->SetBackgroundColor(0, 0, 0);
    title->GetTextProperty()->SetBackgroundOpacity(0.55);
    renderer->AddActor2D(title);
    picker->PickFromListOn();
    picker->AddPickList(points.actor);
    picker->SetTolerance(0.004);
  }
  ~Impl() {
    for (auto* l : {&points, &emphasis, &highlight, &boxes, &highlightBox, &marker})
      renderer->RemoveActor(l->actor);
    renderer->RemoveActor2D(title);
  }
};

ViewScene::ViewScene(vtkRenderer* renderer, ViewKind kind)
    : kind_(kind), impl_(std::make_unique<Impl>(renderer)) {}
ViewScene::~ViewScene() = default;

long long ViewScene::shownPoints() const {
  return static_cast<long long>(impl_->refs.size());
}

PointRef ViewScene::pointRef(long long shownId) const {
  if (shownId < 0 || shownId >= shownPoints()) return {};
  return impl_->refs[static_cast<std::size_t>(shownId)];
}

std::optional<PointRef> ViewScene::pick(double x, double y) const {
  if (!impl_->picker->Pick(x, y, 0, impl_->renderer)) return std::nullopt;
  const vtkIdType id = impl_->picker->GetPointId();
  if (id < 0 || id >= shownPoints()) return std::nullopt;
  return impl_->refs[static_cast<std::size_t>(id)];
}

namespace {

struct Hasher {
  std::size_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  template <typename T>
  void vector(const std::vector<T>& v) {
    value(v.size());
    // Word-wise for speed: these run over every point.
    for (const T& x : v) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ull;
  }
};

}  // namespace

std::size_t ViewScene::contentFingerprint(const SceneData& data, const ViewStyle& style) const {
  Hasher h;
  h.value(data.pair);
  h.value(data.result != nullptr);
  h.value(style.pointSize);
  h.value(style.fontSize);
  h.value(style.legend);
  h.value(style.title);
  h.value(style.highlightCluster);
  h.value(style.marker);
  h.value(style.widthPx);
  const dor::PipelineResult* r = data.result;
  if (r && style.highlightCluster >= 0)
    for (const auto& c : r->clusters)
      if (c.id == style.highlightCluster) {
        h.value(c.frame);
        h.vector(c.indices);
      }
  if (viewHasColourModes(kind_)) {
    h.value(style.mode);
    if (style.mode == ColourMode::Height) h.value(std::make_pair(style.heightRange.lo, style.heightRange.hi));
    if (style.mode == ColourMode::Height) h.value(style.heightRange.automatic);
    if (style.mode == ColourMode::Intensity)
      h.value(std::make_pair(style.intensityRange.lo, style.intensityRange.hi));
    if (style.mode == ColourMode::Intensity) h.value(style.intensityRange.automatic);
    if (style.mode == ColourMode::Truth || style.mode == ColourMode::Outcome) h.value(data.truth);
  }
  if (!r) return h.h;
  const bool isB = kind_ == ViewKind::B;
  if (isB) h.value(r->b_in_a.get());
  if (viewHasColourModes(kind_)) {
    const dor::FrameLabels& f = isB ? r->b : r->a;
    if (style.mode == ColourMode::Label || style.mode == ColourMode::Outcome) h.vector(f.labels);
    if (style.mode == ColourMode::Cluster) h.vector(f.cluster);
    if (style.mode == ColourMode::Cluster)
      for (const auto& c : r->clusters) h.value(c.match);
  } else {
    h.value(r->b_in_a.get());
    for (const auto& c : r->clusters) h.value(c.match);
    h.vector(r->a.cluster);
    h.vector(r->b.cluster);
    if (kind_ == ViewKind::Removed) {
      h.vector(r->a.labels);
      h.vector(r->b.labels);
      for (const auto& c : r->clusters) h.value(c.ambiguous);
    }
  }
  return h.h;
}

bool ViewScene::update(const SceneData& data, const ViewStyle& style) {
  const std::size_t fingerprint = contentFingerprint(data, style);
  if (fingerprint == fingerprint_ && fingerprint_ != 0) return false;
  fingerprint_ = fingerprint;
  Impl& m = *impl_;
  PointBuffer buffer, overlay, emphasis;
  BoxBuffer boxes, highlightBox;
  const int fontSize = style.fontSize;
  std::vector<std::pair<Rgb, std::string>> swatches;
  std::string title = viewTitle(kind_);
  const dor::PipelineResult* result = data.result;
  const dor::FramePair* pair = data.pair;
  const dor::Cluster* selected = nullptr;
  if (result)
    for (const auto& c : result->clusters)
      if (c.id == style.highlightCluster) selected = &c;

  const auto colourKey = result ? clusterColourIds(*result) : std::unordered_map<int, int>{};
  auto clusterRgb = [&](int id) {
    const auto it = colourKey.find(id);
    return clusterColour(it == colourKey.end() ? id : it->second);
  };
  const GroundTruth* truth = data.truth;
  auto truthOf = [&](int frame) -> const std::vector<std::uint32_t>* {
    if (!truth || !pair) return nullptr;
    const auto& t = truth->of(frame);
    return t.size() == (frame == 0 ? pair->a.size() : pair->b.size()) && !t.empty() ? &t : nullptr;
  };
  auto colourOf = [&](const dor::Point& p, const dor::FrameLabels* labels, std::size_t i,
                      const std::vector<std::uint32_t>* frameTruth) -> Rgb {
    switch (style.mode) {
      case ColourMode::Height:
        return heightColour(unit(p.z, style.heightRange));
      case ColourMode::Intensity:
        return intensityColour(unit(p.intensity, style.intensityRange));
      case ColourMode::Label:
        return labels ? labelColour(labels->labels[i]) : labelColour(0);
      case ColourMode::Cluster:
        return labels ? clusterRgb(labels->cluster[i]) : colours::kDimmed;
      case ColourMode::Truth:
        return frameTruth ? truthColour(dor::isMovingClass((*frameTruth)[i])) : colours::kDimmed;
      case ColourMode::Outcome:
        if (!frameTruth || !labels) return colours::kDimmed;
        return outcomeColour(dor::isMovingClass((*frameTruth)[i]),
                             labels->labels[i] == static_cast<std::uint8_t>(dor::PointLabel::Dynamic));
    }
    return kWhite;
  };
  // The frame's points as the view shows them (B in A's frame).
  auto cloudOf = [&](int frame) -> dor::Cloud::ConstPtr {
    if (frame == 0) return pair->a.cloud;
    if (result && result->b_in_a) return result->b_in_a;
    auto moved = std::make_shared<dor::Cloud>();
    const Eigen::Matrix4f t = pair->b_to_a.cast<float>();
    moved->reserve(pair->b.size());
    for (auto p : *pair->b.cloud) {
      p.getVector4fMap() = t * Eigen::Vector4f(p.x, p.y, p.z, 1);
      moved->push_back(p);
    }
    return moved;
  };
  auto addHighlight = [&](int frame, const dor::Cloud& cloud) {
    if (!selected || selected->frame != frame) return;
    for (int i : selected->indices)
      overlay.add(cloud[static_cast<std::size_t>(i)], colours::kHighlight, {frame, i});
  };

  if (pair && (kind_ == ViewKind::A || kind_ == ViewKind::B)) {
    const int frame = kind_ == ViewKind::A ? 0 : 1;
    const auto cloud = cloudOf(frame);
    const dor::FrameLabels* labels = result ? (frame == 0 ? &result->a : &result->b) : nullptr;
    const auto* frameTruth = truthOf(frame);
    buffer.reserve(cloud->size());
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const auto& p = (*cloud)[i];
      if (finite(p)) buffer.add(p, colourOf(p, labels, i, frameTruth), {frame, static_cast<int>(i)});
    }
    addHighlight(frame, *cloud);
    title += " - " + thousands(buffer.size()) + " points";
    if (style.mode == ColourMode::Label && labels) {
      for (std::uint8_t l = 0; l < 4; ++l) {
        const auto label = static_cast<dor::PointLabel>(l);
        swatches.push_back(
            {labelColour(l), std::string(l == 3 ? "dynamic (removed)" : dor::labelName(label)) + ": " +
                                 thousands(result->count(*labels, label))});
      }
    } else if (style.mode == ColourMode::Cluster && labels) {
      int n = 0;
      for (const auto& c : result->clusters) n += c.frame == frame;
      swatches = {{clusterColour(0), "clusters, one colour each: " + std::to_string(n)},
                  {colours::kDimmed, "not in a cluster"}};
    } else if ((style.mode == ColourMode::Truth || style.mode == ColourMode::Outcome) && !frameTruth) {
      swatches = {{colours::kDimmed, "no ground truth for this frame"}};
    } else if (style.mode == ColourMode::Truth) {
      std::size_t moving = 0;
      for (auto label : *frameTruth) moving += dor::isMovingClass(label);
      swatches = {{truthColour(false), "static (truth): " + thousands(frameTruth->size() - moving)},
                  {truthColour(true), "moving (truth): " + thousands(moving)}};
    } else if (style.mode == ColourMode::Outcome && labels) {
      std::array<std::size_t, 4> n{};  // [moving][removed]
      for (std::size_t i = 0; i < frameTruth->size(); ++i)
        ++n[2 * dor::isMovingClass((*frameTruth)[i]) +
            (labels->labels[i] == static_cast<std::uint8_t>(dor::PointLabel::Dynamic))];
      swatches = {{outcomeColour(false, false), "static, kept: " + thousands(n[0])},
                  {outcomeColour(false, true), "static, removed (wrong): " + thousands(n[1])},
                  {outcomeColour(true, false), "moving, kept (missed): " + thousands(n[2])},
                  {outcomeColour(true, true), "moving, removed: " + thousands(n[3])}};
    }
  } else if (pair && result && kind_ == ViewKind::Clusters) {
    const auto a = cloudOf(0), b = cloudOf(1);
    buffer.reserve(a->size() + b->size() / 2);
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& p = (*a)[i];
      if (!finite(p)) continue;
      const int id = result->a.cluster[i];
      buffer.add(p, id < 0 ? colours::kDimmed : clusterRgb(id), {0, static_cast<int>(i)});
    }
    for (std::size_t i = 0; i < b->size(); ++i) {
      const auto& p = (*b)[i];
      const int id = result->b.cluster[i];
      if (id >= 0 && finite(p)) buffer.add(p, clusterRgb(id), {1, static_cast<int>(i)});
    }
    addHighlight(0, *a);
    addHighlight(1, *b);
    int na = 0, nb = 0;
    for (const auto& c : result->clusters) (c.frame == 0 ? na : nb)++;
    title += " - " + std::to_string(na) + " + " + std::to_string(nb) + " clusters";
    swatches = {{clusterColour(0), "a cluster, one colour each (B tracked: its A match's)"},
                {colours::kDimmed, "ground and noise of A (dimmed)"}};
  } else if (pair && result && kind_ == ViewKind::Removed) {
    const auto a = cloudOf(0);
    buffer.reserve(a->size());
    std::size_t removed = 0;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& p = (*a)[i];
      if (!finite(p)) continue;
      const auto label = static_cast<dor::PointLabel>(result->a.labels[i]);
      Rgb c = label == dor::PointLabel::Ground ? kGroundGrey : colours::kStaticScene;
      if (label == dor::PointLabel::Dynamic) {
        c = colours::kRemoved;
        ++removed;
        emphasis.add(p, c, {0, static_cast<int>(i)});  // drawn larger on top
      }
      buffer.add(p, c, {0, static_cast<int>(i)});
    }
    addHighlight(0, *a);
    int objects = 0, ambiguous = 0;
    for (const auto& c : result->clusters) {
      // A close call is boxed whichever side it went to: its points say which.
      if (c.ambiguous) {
        boxes.add(c.min, c.max, colours::kAmbiguous);
        ++ambiguous;
      } else if (c.dynamic) {
        boxes.add(c.min, c.max, c.frame == 0 ? colours::kRemoved : colours::kRemovedInB);
      }
      objects += c.dynamic && c.frame == 0 && c.part_of < 0;  // a part taken in a shadow is no other object
    }
    title += " - " + std::to_string(objects) + (objects == 1 ? " object, " : " objects, ") +
             thousands(removed) + " points of A";
    swatches = {{colours::kStaticScene, "static scene of A"},
                {colours::kRemoved, "removed from A (box: its extent)"},
                {colours::kRemovedInB, "box: removed object in B"}};
    if (ambiguous > 0)
      swatches.push_back({colours::kAmbiguous, "box: ambiguous, kept or removed as its points show: " +
                                                   std::to_string(ambiguous)});
  } else if (pair) {
    title += " - waiting for the pipeline";
  }
  if (selected) {
    highlightBox.add(selected->min - Eigen::Vector3f::Constant(0.15),
                     selected->max + Eigen::Vector3f::Constant(0.15), colours::kHighlight);
    title += "  [cluster " + std::to_string(selected->id) + "]";
  }

  BoxBuffer marker;
  if (pair) {
    // The sensor of A: a short arrow along its x axis (forward).
    const Eigen::Vector3f o = pair->a.sensor_origin;
    marker.line(o + Eigen::Vector3f(-1, 0, 0), o + Eigen::Vector3f(2.5f, 0, 0), kWhite);
    marker.line(o + Eigen::Vector3f(2.5f, 0, 0), o + Eigen::Vector3f(1.5f, 0.7f, 0), kWhite);
    marker.line(o + Eigen::Vector3f(2.5f, 0, 0), o + Eigen::Vector3f(1.5f, -0.7f, 0), kWhite);
    // The picked point: a cross through it, in every view (they share A's frame).
    const PointRef& m = style.marker;
    if (m.index >= 0 &&
        (m.frame == 0 ? pair->a.size() : pair->b.size()) > static_cast<std::size_t>(m.index)) {
      const auto cloud = cloudOf(m.frame);
      const auto& p = (*cloud)[static_cast<std::size_t>(m.index)];
      if (finite(p)) {
        const Eigen::Vector3f c(p.x, p.y, p.z);
        for (int axis = 0; axis < 3; ++axis) {
          const Eigen::Vector3f d = Eigen::Vector3f::Unit(axis) * 0.8f;
          marker.line(c - d, c + d, colours::kMarker);
        }
      }
    }
  }

  fill(m.points.poly, buffer);
  fill(m.emphasis.poly, emphasis);
  fill(m.marker.poly, marker);
  fill(m.highlight.poly, overlay);
  fill(m.boxes.poly, boxes);
  fill(m.highlightBox.poly, highlightBox);
  m.refs = std::move(buffer.refs);
  m.points.actor->GetProperty()->SetPointSize(static_cast<float>(style.pointSize));
  m.highlight.actor->GetProperty()->SetPointSize(static_cast<float>(style.pointSize + 2));
  m.emphasis.actor->GetProperty()->SetPointSize(static_cast<float>(style.pointSize + 2));
  m.emphasis.actor->SetVisibility(!emphasis.refs.empty());
  m.boxes.actor->SetVisibility(!boxes.empty());
  m.highlight.actor->SetVisibility(!overlay.refs.empty());
  m.highlightBox.actor->SetVisibility(selected != nullptr);

  // A title wider than its view breaks before its counts (characters are about 0.6 em wide).
  const auto dash = title.find(" - ");
  if (style.widthPx > 0 && dash != std::string::npos &&
      0.6 * (fontSize + 2) * static_cast<double>(title.size()) > 0.95 * style.widthPx)
    title.replace(dash, 3, "\n");
  m.title->SetInput(title.c_str());
  m.title->GetTextProperty()->SetFontSize(fontSize + 2);
  m.title->SetVisibility(style.title);
  m.legend.clear();
  if (style.legend) {
    if (viewHasColourModes(kind_) && style.mode == ColourMode::Height)
      m.legend.colourBar(heightColour, "height (m)", style.heightRange, 1, fontSize);
    else if (viewHasColourModes(kind_) && style.mode == ColourMode::Intensity)
      m.legend.colourBar(intensityColour, "intensity", style.intensityRange, 2, fontSize);
    else if (!swatches.empty())
      m.legend.swatches(swatches, fontSize);
  }
  return true;
}

}  // namespace dor::ui
