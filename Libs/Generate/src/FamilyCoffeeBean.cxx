// Coffee beans (Chapters 5 and 6): a large ellipsoid minus one or two ellipsoidal slots whose
// position across the bean ~ U[-B/3, B/3] and width ~ N(mean, sd); landmarks: 3 on the floor of
// each slot, 1 on the ridge between two slots.
#include <algorithm>
#include <cmath>

#include "FamilyInternal.h"

namespace pssm::generate {

using detail::centerOf;
using detail::num;

namespace {

struct Slot {
  double y = 0, width = 0;
};

double drawWidth(const GenerateOptions& o, Random& rng, const std::string& name) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double w = detail::normal(rng, o.slotWidthMean, o.slotWidthSd);
    if (w >= o.slotWidthMin) return w;
  }
  throw InvalidArgument("shape " + name + ": no slot width >= " + num(o.slotWidthMin) + " in 1000 draws from N(" +
                        num(o.slotWidthMean) + ", " + num(o.slotWidthSd) + ")");
}

std::vector<Slot> drawSlots(const GenerateOptions& o, Random& rng, const std::string& name) {
  const double B = o.beanAxes[1];
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<Slot> slots(static_cast<size_t>(o.slots));
    for (auto& s : slots) {
      s.y = detail::uniform(rng, -B / 3, B / 3);
      s.width = drawWidth(o, rng, name);
    }
    std::sort(slots.begin(), slots.end(), [](const Slot& a, const Slot& b) { return a.y < b.y; });
    bool separated = true;
    for (size_t i = 1; i < slots.size(); ++i)
      separated = separated && slots[i].y - slots[i - 1].y >= 0.5 * (slots[i].width + slots[i - 1].width) + o.ridgeGap;
    if (separated) return slots;
  }
  throw InvalidArgument("shape " + name + ": no two slots separated by a ridge of at least " + num(o.ridgeGap) +
                        " found in 1000 draws; reduce <slot_width_mean> or <ridge_min_gap>, or widen the bean");
}

}  // namespace

void drawCoffeeBeans(const GenerateOptions& o, Random& rng, Cohort& c) {
  const int n = o.count;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  const Vector3 ctr = centerOf<3>(o), axes(o.beanAxes[0], o.beanAxes[1], o.beanAxes[2]);
  const double B = axes.y(), C = axes.z(), L = o.slotLength, Dp = o.slotDepth;
  c.pointsAreLandmarks = true;
  for (int s = 0; s < o.slots; ++s) {
    c.valueColumns.push_back("slot_y_" + std::to_string(s + 1));
    c.valueColumns.push_back("slot_width_" + std::to_string(s + 1));
  }
  for (int k = 0; k < n; ++k) {
    ShapeRecord r;
    r.name = shapeName(prefix, k, n);
    r.group = groupOf(k, n, o.groups);
    const std::vector<Slot> slots = drawSlots(o, rng, r.name);
    Ellipsoid body(ctr, axes);
    std::vector<Ellipsoid> cutters;
    for (const auto& s : slots) {
      // slot centred on the top of the body at (0, y), long along x, deep along z
      const Vector3 sc = ctr + Vector3(0, s.y, C * std::sqrt(1 - s.y * s.y / (B * B)));
      cutters.emplace_back(sc, Vector3(L, 0.5 * s.width, Dp));
      r.values.push_back(s.y);
      r.values.push_back(s.width);
    }
    std::vector<Vector3> marks;
    for (const auto& cut : cutters)
      for (double x : {-0.5 * L, 0.0, 0.5 * L})
        marks.push_back(cut.center() + Vector3(x, 0, -Dp * std::sqrt(1 - x * x / (L * L))));
    if (slots.size() == 2) {
      const double y = 0.5 * ((slots[0].y + 0.5 * slots[0].width) + (slots[1].y - 0.5 * slots[1].width));
      marks.push_back(ctr + Vector3(0, y, C * std::sqrt(1 - y * y / (B * B))));
    }
    auto shape = std::make_shared<SlottedEllipsoid>(body, cutters);
    r.points.resize(static_cast<Eigen::Index>(marks.size()), 3);
    for (size_t i = 0; i < marks.size(); ++i) {
      if (std::fabs(shape->value(marks[i])) > 1e-9)
        throw InvalidArgument("shape " + r.name + ": landmark " + std::to_string(i) +
                              " is not on the surface (the slot floor leaves the body); increase <slot_depth> "
                              "or reduce <slot_half_length>");
      r.points.row(static_cast<Eigen::Index>(i)) = marks[i].transpose();
    }
    r.shape3 = shape;
    c.shapes.push_back(std::move(r));
  }
}

}  // namespace pssm::generate
