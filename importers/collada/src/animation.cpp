// Animations: samplers and channels (nested <animation> elements), targets of
// whole transforms, matrix elements "(i)(j)" and members ".X/.Y/.Z/.ANGLE";
// LINEAR/STEP/BEZIER/HERMITE curves. Every animated node's transform stack is
// evaluated at the union of its key times (plus dense samples inside curved
// segments), converted to engine space and decomposed into T/R/S tracks.
#include "collada_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <span>
#include <unordered_set>

#include <glm/gtc/matrix_access.hpp>

namespace ossa::collada {
namespace {

enum class Interp : std::uint8_t { linear, step, bezier, hermite };

/// More keys than this for one node (about 4.6 hours at 60 Hz) is a hostile file.
constexpr std::size_t kMaxKeysPerNode = 1'000'000;

struct Curve {
  /// Key times: a view of the INPUT array, or of own_times when the accessor
  /// is strided (a moved Curve keeps its vector's buffer, so the view stays valid).
  std::span<const float> times;
  std::vector<float> own_times;
  const Source* output = nullptr;
  const Source* in_tan = nullptr;
  const Source* out_tan = nullptr;
  bool tan2d = false;
  /// Per key; empty when every key uses `uniform` (the common case, no allocation).
  std::vector<Interp> interp;
  Interp uniform = Interp::linear;
  std::size_t dim = 1;
  Interp at(std::size_t key) const { return interp.empty() ? uniform : interp[key]; }
};

struct Channel {
  pugi::xml_node xml;
  std::vector<std::int32_t> nodes;  ///< scene nodes (an id instanced several times animates each)
  std::size_t op = 0;               ///< index into the node's ops
  std::size_t first = 0;            ///< first op value written
  Curve curve;
  pugi::xml_node animation;  ///< the innermost enclosing <animation> (its parents enclose it too)
  std::int32_t morph_channel = -1;  ///< >= 0: the channel animates this morph weight (no nodes)
};

float tangentX(const Curve& c, const Source* s, std::size_t key, std::size_t comp, bool in) {
  if (c.tan2d) return s->at(key, comp * 2);
  float t0 = c.times[key];
  float seg = in ? (key > 0 ? t0 - c.times[key - 1] : 0.0f) : (key + 1 < c.times.size() ? c.times[key + 1] - t0 : 0.0f);
  return in ? t0 - seg / 3.0f : t0 + seg / 3.0f;
}
/// The tangent's value component as given (2D: the control point's value; 1D: a Hermite-style tangent).
float tangentY(const Curve& c, const Source* s, std::size_t key, std::size_t comp) {
  return c.tan2d ? s->at(key, comp * 2 + 1) : s->at(key, comp);
}
/// The Bezier control value of a key's tangent. 2D tangents are control points;
/// 1D tangents (older exporters, e.g. ColladaMaya 2.x) are slopes per segment,
/// whose control value is the key's value -/+ a third of the tangent.
float controlY(const Curve& c, const Source* s, std::size_t key, std::size_t comp, bool in) {
  float t = tangentY(c, s, key, comp);
  if (c.tan2d) return t;
  float v = c.output->at(key, comp);
  return in ? v - t / 3.0f : v + t / 3.0f;
}

float bezier(float p0, float c0, float c1, float p1, float s) {
  float u = 1.0f - s;
  return u * u * u * p0 + 3.0f * u * u * s * c0 + 3.0f * u * s * s * c1 + s * s * s * p1;
}

/// Evaluates components [0, dim) of the curve at time t into out[0..dim):
/// the key interval is found once for all of them. `cursor` is the interval
/// found last time: baking walks forward in time, so it usually moves by a step.
void evaluate(const Curve& c, float t, float* out, std::size_t& cursor) {
  const std::size_t n = c.times.size(), dim = c.dim;
  if (t <= c.times.front() || t >= c.times.back()) {
    const std::size_t key = t <= c.times.front() ? 0 : n - 1;
    for (std::size_t k = 0; k < dim; ++k) out[k] = c.output->at(key, k);
    return;
  }
  // The last key at or before t (t is inside the curve here, before its last key).
  std::size_t i = cursor;
  if (i + 1 >= n || c.times[i] > t) i = static_cast<std::size_t>(std::upper_bound(c.times.begin(), c.times.end(), t) - c.times.begin()) - 1;
  while (c.times[i + 1] <= t) ++i;
  cursor = i;
  const Interp interp = c.at(i);
  float t0 = c.times[i], t1 = c.times[i + 1];
  float span = t1 - t0;
  if (!(span > 0.0f)) {
    for (std::size_t k = 0; k < dim; ++k) out[k] = c.output->at(i + 1, k);
    return;
  }
  float s = (t - t0) / span;
  for (std::size_t k = 0; k < dim; ++k) {
    float v0 = c.output->at(i, k), v1 = c.output->at(i + 1, k);
    switch (interp) {
      case Interp::step: out[k] = v0; break;
      case Interp::linear: out[k] = v0 + (v1 - v0) * s; break;
      case Interp::hermite: {
        float m0 = tangentY(c, c.out_tan, i, k), m1 = tangentY(c, c.in_tan, i + 1, k);
        float s2 = s * s, s3 = s2 * s;
        out[k] = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * m1;
        break;
      }
      case Interp::bezier: {
        float cx0 = std::clamp(tangentX(c, c.out_tan, i, k, false), t0, t1);
        float cx1 = std::clamp(tangentX(c, c.in_tan, i + 1, k, true), t0, t1);
        float cy0 = controlY(c, c.out_tan, i, k, false), cy1 = controlY(c, c.in_tan, i + 1, k, true);
        // x(s) is monotonic with the control times clamped into [t0, t1]: bisect for s.
        float lo = 0.0f, hi = 1.0f, u = s;
        for (int it = 0; it < 40; ++it) {
          u = 0.5f * (lo + hi);
          if (bezier(t0, cx0, cx1, t1, u) < t) lo = u;
          else hi = u;
        }
        out[k] = bezier(v0, cy0, cy1, v1, u);
        break;
      }
    }
  }
}

int memberIndex(OpKind kind, std::string_view m) {
  if (m == "X") return 0;
  if (m == "Y") return 1;
  if (m == "Z") return 2;
  if (m == "ANGLE") return kind == OpKind::rotate ? 3 : -1;
  if (kind == OpKind::rotate && m == "W") return 3;
  return -1;
}

/// The sources a <sampler> names, by semantic.
struct SamplerInputs {
  const Source* input = nullptr;
  const Source* interp = nullptr;
};

/// The <sampler> of channel `ch`: INPUT and INTERPOLATION, and the curve's OUTPUT and tangents.
Result<pugi::xml_node> readSampler(Doc& doc, pugi::xml_node ch, Curve& curve, SamplerInputs& in) {
  auto samplerRef = doc.ref(ch, "source");
  if (!samplerRef) return samplerRef.error();
  pugi::xml_node sampler = *samplerRef;
  if (std::strcmp(sampler.name(), "sampler") != 0)
    return doc.error(ch, Errc::invalid_data, std::string("channel source is a <") + sampler.name() + ">, not a <sampler>");
  for (pugi::xml_node i : childrenNamed(sampler, "input")) {
    const std::string_view sem = attr(i, "semantic").value();
    const Source** slot = sem == "INPUT" ? &in.input : sem == "OUTPUT" ? &curve.output : sem == "INTERPOLATION" ? &in.interp
                        : sem == "IN_TANGENT" ? &curve.in_tan : sem == "OUT_TANGENT" ? &curve.out_tan : nullptr;
    if (!slot) continue;
    auto s = getSource(doc, i, attr(i, "source").value(), 1);
    if (!s) return s.error();
    *slot = *s;
  }
  if (!in.input || !curve.output) return doc.error(sampler, Errc::invalid_data, "the <sampler> needs an INPUT and an OUTPUT");
  if (in.input->is_names || curve.output->is_names)
    return doc.error(sampler, Errc::invalid_data, "the sampler's INPUT and OUTPUT must be float arrays");
  if (curve.output->count != in.input->count)
    return doc.error(sampler, Errc::invalid_data,
                     "the sampler has " + std::to_string(in.input->count) + " INPUT times but " +
                         std::to_string(curve.output->count) + " OUTPUT values");
  return sampler;
}

/// The key times (a view of INPUT, or a copy when strided), non-decreasing.
Status readTimes(Doc& doc, const Source* input, Curve& curve) {
  if (input->stride == 1) {
    curve.times = std::span<const float>(input->floats.data() + input->offset, input->count);
  } else {
    curve.own_times.resize(input->count);
    for (std::size_t i = 0; i < input->count; ++i) curve.own_times[i] = input->at(i, 0);
    curve.times = curve.own_times;
  }
  for (std::size_t i = 1; i < curve.times.size(); ++i)
    if (curve.times[i] < curve.times[i - 1])
      return doc.error(input->node, Errc::invalid_data, "INPUT times decrease at key " + std::to_string(i));
  return {};
}

/// Per-key interpolations (uniform unless they differ); `curved` when some key is BEZIER or HERMITE.
Status readInterpolations(Doc& doc, const Source* interp, std::size_t keys, Curve& curve, bool& curved) {
  curved = false;
  if (!interp) return {};
  if (!interp->is_names || interp->count != keys)
    return doc.error(interp->node, Errc::invalid_data, "INTERPOLATION must name one interpolation per key");
  for (std::size_t i = 0; i < interp->count; ++i) {
    std::string_view v = interp->name(i);
    Interp k = Interp::linear;
    if (v == "STEP") k = Interp::step;
    else if (v == "BEZIER") { k = Interp::bezier; curved = true; }
    else if (v == "HERMITE") { k = Interp::hermite; curved = true; }
    else if (v != "LINEAR") doc.warn("interpolation '" + std::string(v) + "' is not supported; LINEAR is used");
    if (i == 0) curve.uniform = k;
    if (k != curve.uniform && curve.interp.empty()) curve.interp.assign(interp->count, curve.uniform);
    if (!curve.interp.empty()) curve.interp[i] = k;
  }
  return {};
}

/// Curved keys need both tangents with a usable shape (1D or 2D); else they are read as LINEAR.
void checkTangents(Doc& doc, std::string_view target, std::size_t keys, std::size_t dim, Curve& curve) {
  const Source* tans[2] = {curve.in_tan, curve.out_tan};
  bool ok = tans[0] && tans[1];
  for (const Source* t : tans) {
    if (!t) continue;
    if (t->is_names || t->count != keys) ok = false;
    else if (t->stride >= 2 * dim && !(dim == 1 && t->stride == 1)) curve.tan2d = true;
    else if (t->stride < dim) ok = false;
  }
  if (ok)
    for (const Source* t : tans)
      if (!t->fits(curve.tan2d ? 2 * dim : dim)) ok = false;
  if (ok) return;
  doc.warn("target '" + std::string(target) + "': BEZIER/HERMITE keys without usable IN_TANGENT/OUT_TANGENT are read as LINEAR");
  auto linearise = [](Interp& i) {
    if (i == Interp::bezier || i == Interp::hermite) i = Interp::linear;
  };
  linearise(curve.uniform);
  for (Interp& i : curve.interp) linearise(i);
}

/// Reads the <sampler> of channel `ch` into `curve` (`dim` values per key);
/// `empty` when it has no keys (the channel is skipped).
Status readCurve(Doc& doc, pugi::xml_node ch, std::string_view target, std::size_t dim, Curve& curve, bool& empty) {
  SamplerInputs in;
  auto sampler = readSampler(doc, ch, curve, in);
  if (!sampler) return sampler.error();
  if (curve.output->stride < dim)
    return doc.error(curve.output->node, Errc::invalid_data,
                     "OUTPUT has stride " + std::to_string(curve.output->stride) + " but target '" + std::string(target) + "' needs " +
                         std::to_string(dim) + " values per key");
  OSSA_TRY(requireWidth(doc, curve.output, dim));
  if (in.input->count == 0) {
    empty = true;
    return {};
  }
  OSSA_TRY(readTimes(doc, in.input, curve));
  bool curved = false;
  OSSA_TRY(readInterpolations(doc, in.interp, in.input->count, curve, curved));
  if (curved) checkTangents(doc, target, in.input->count, dim, curve);
  return {};
}

/// A weight track from a channel that targets a morph weight: its keys, plus
/// dense samples inside curved segments (as node channels get).
WeightTrack bakeWeights(const Channel& c, const std::vector<MorphChannel>& morphs, float rate) {
  WeightTrack w;
  w.channel = c.morph_channel;
  w.name = morphs[static_cast<std::size_t>(c.morph_channel)].name;
  const Curve& cv = c.curve;
  bool allStep = cv.times.size() > 1;
  std::vector<float> times;
  for (std::size_t i = 0; i < cv.times.size(); ++i) {
    times.push_back(cv.times[i]);
    if (i + 1 == cv.times.size()) break;
    const Interp ki = cv.at(i);
    if (ki != Interp::step) allStep = false;
    if (ki != Interp::bezier && ki != Interp::hermite) continue;
    const float span = cv.times[i + 1] - cv.times[i];
    const auto steps = std::min<std::size_t>(static_cast<std::size_t>(std::ceil(span * rate)), kMaxKeysPerNode);
    for (std::size_t k = 1; k < steps && times.size() < kMaxKeysPerNode; ++k)
      times.push_back(cv.times[i] + span * static_cast<float>(k) / static_cast<float>(steps));
  }
  times.erase(std::unique(times.begin(), times.end(), [](float a, float b) { return std::abs(a - b) <= 1e-6f; }), times.end());
  w.weights.interpolation = allStep ? Interpolation::step : Interpolation::linear;
  std::size_t cursor = 0;
  for (float t : times) {
    float v = 0.0f;
    evaluate(cv, t, &v, cursor);
    w.weights.times.push_back(t);
    w.weights.values.push_back(v);
  }
  return w;
}

/// Warns once per target that its channel is skipped.
struct SkippedTargets {
  Doc& doc;
  std::unordered_set<std::string> warned;
  void operator()(std::string_view target, const std::string& why) {
    if (warned.insert(std::string(target)).second)
      doc.warn("animation target '" + std::string(target) + "' " + why + "; the channel is skipped");
  }
};

/// "(i)" or "(i)(j)" into indices 0..15; false when malformed.
bool parseElementSelector(std::string_view selector, std::vector<int>& idx) {
  std::size_t p = 0;
  while (p < selector.size() && selector[p] == '(') {
    std::size_t q = selector.find(')', p);
    if (q == std::string_view::npos) return false;
    std::string num(selector.substr(p + 1, q - p - 1));
    char* endp = nullptr;
    long lv = std::strtol(num.c_str(), &endp, 10);
    if (endp == num.c_str() || *endp || lv < 0 || lv > 15) return false;
    idx.push_back(static_cast<int>(lv));
    p = q + 1;
  }
  return !idx.empty() && idx.size() <= 2 && p == selector.size();
}

/// The values of transform `top` a selector (".X", "(i)", "(i)(j)") animates:
/// the first into `first`, their count into `dim`. Returns why it cannot, or "".
std::string selectValues(const TransformOp& top, std::string_view selector, std::size_t& first, std::size_t& dim) {
  first = 0;
  dim = static_cast<std::size_t>(top.size);
  if (selector.empty()) return {};
  if (selector.front() == '.') {
    int m = memberIndex(top.kind, selector.substr(1));
    if (m < 0) return "has a member selector that is not supported";
    first = static_cast<std::size_t>(m);
    dim = 1;
    return {};
  }
  // "(i)" or "(i)(j)": for a matrix, (i)(j) is column i, row j (as 3ds Max writes it).
  std::vector<int> idx;
  if (!parseElementSelector(selector, idx)) return "has a malformed element selector";
  std::size_t flat = idx.size() == 2 ? static_cast<std::size_t>(idx[1] * 4 + idx[0]) : static_cast<std::size_t>(idx[0]);
  if (idx.size() == 2 && (top.kind != OpKind::matrix || idx[0] > 3 || idx[1] > 3)) return "selects outside its transform";
  if (flat >= dim) return "selects outside its transform";
  first = flat;
  dim = 1;
  return {};
}

/// One <channel> that targets a node transform ("node/sid.X"), into `c`;
/// false (with a warning) when it names nothing Ossa animates.
bool resolveNodeTarget(const Scene& scene, std::string_view target, SkippedTargets& skip, Channel& c) {
  std::size_t slash = target.find('/');
  if (slash == std::string::npos || slash == 0) {
    skip(target, "does not name a node transform");
    return false;
  }
  std::string_view id(target.data(), slash);
  std::string_view rest(target.data() + slash + 1, target.size() - slash - 1);
  std::size_t sel = rest.find_first_of(".(");
  std::string_view sid = rest.substr(0, sel);
  std::string_view selector = sel == std::string_view::npos ? std::string_view() : rest.substr(sel);
  auto range = scene.by_id.equal_range(id);
  for (auto it = range.first; it != range.second; ++it) c.nodes.push_back(it->second);
  if (c.nodes.empty()) {
    skip(target, "names no node of the scene");
    return false;
  }
  std::sort(c.nodes.begin(), c.nodes.end());
  const SceneNode& sn = scene.nodes[static_cast<std::size_t>(c.nodes.front())];
  std::size_t op = sn.ops.size();
  for (std::size_t i = 0; i < sn.ops.size() && op == sn.ops.size(); ++i)
    if (sn.ops[i].sid == sid) op = i;
  if (op == sn.ops.size()) {
    skip(target, "names no transform of node '" + std::string(id) + "'");
    return false;
  }
  c.op = op;
  std::size_t dim = 0;
  if (std::string why = selectValues(sn.ops[op], selector, c.first, dim); !why.empty()) {
    skip(target, why);
    return false;
  }
  c.curve.dim = dim;
  return true;
}

/// Reads one <channel> of animation `anim` into `channels` (unless skipped or empty).
Status readChannel(Doc& doc, const Scene& scene, pugi::xml_node ch, pugi::xml_node anim, SkippedTargets& skip,
                   std::vector<Channel>& channels) {
  const std::string_view target = attr(ch, "target").value();
  Channel c;
  c.xml = ch;
  c.animation = anim;
  if (const std::int32_t weight = morphWeightChannel(doc, target); weight >= 0) {
    c.morph_channel = weight;
    c.curve.dim = 1;
  } else if (!resolveNodeTarget(scene, target, skip, c)) {
    return {};
  }
  bool empty = false;
  OSSA_TRY(readCurve(doc, ch, target, c.curve.dim, c.curve, empty));
  if (!empty) channels.push_back(std::move(c));
  return {};
}

/// Every channel of every (nested) <animation>, in document order (explicit stack).
Status collectChannels(Doc& doc, const Scene& scene, std::vector<Channel>& channels) {
  std::vector<pugi::xml_node> stack;
  for (pugi::xml_node lib : childrenNamed(doc.root, "library_animations"))
    for (pugi::xml_node a : childrenNamed(lib, "animation")) stack.push_back(a);
  std::reverse(stack.begin(), stack.end());
  SkippedTargets skip{doc, {}};
  while (!stack.empty()) {
    pugi::xml_node anim = stack.back();
    stack.pop_back();
    std::size_t before = stack.size();
    for (pugi::xml_node sub : childrenNamed(anim, "animation")) stack.push_back(sub);
    std::reverse(stack.begin() + static_cast<std::ptrdiff_t>(before), stack.end());
    for (pugi::xml_node ch : childrenNamed(anim, "channel")) OSSA_TRY(readChannel(doc, scene, ch, anim, skip, channels));
  }
  return {};
}

/// A clip as <animation_clip> defines it (a set of animations), or everything.
struct ClipDef {
  std::string name;
  float start = 0.0f;
  float end = -1.0f;
  bool has_end = false;
  std::unordered_set<const void*> animations;
  bool all = false;
};

/// The <animation_clip>s; one clip over everything (named after the file) when there are none.
Result<std::vector<ClipDef>> readClipDefs(Doc& doc) {
  std::vector<ClipDef> defs;
  for (pugi::xml_node lib : childrenNamed(doc.root, "library_animation_clips")) {
    for (pugi::xml_node clip : childrenNamed(lib, "animation_clip")) {
      ClipDef d;
      d.name = attr(clip, "name").value();
      if (d.name.empty()) d.name = attr(clip, "id").value();
      d.start = attr(clip, "start").as_float(0.0f);
      if (attr(clip, "end")) {
        d.end = attr(clip, "end").as_float(0.0f);
        d.has_end = true;
      }
      if (!std::isfinite(d.start) || (d.has_end && !std::isfinite(d.end)))
        return doc.error(clip, Errc::invalid_data, "animation_clip start/end is not a finite number");
      for (pugi::xml_node ia : childrenNamed(clip, "instance_animation")) {
        auto a = doc.ref(ia, "url");
        if (!a) return a.error();
        d.animations.insert(a->internal_object());
      }
      defs.push_back(std::move(d));
    }
  }
  if (defs.empty()) {
    ClipDef d;
    d.name = doc.file.stem().string();
    d.all = true;
    defs.push_back(std::move(d));
  }
  return defs;
}

/// The channels of a clip: those under one of its animations (at any depth).
std::vector<const Channel*> channelsOf(const ClipDef& d, const std::vector<Channel>& channels) {
  std::vector<const Channel*> mine;
  for (const Channel& c : channels) {
    bool in = d.all;
    for (pugi::xml_node a = c.animation; !in && a && nameIs(a.name(), "animation"); a = a.parent())
      if (d.animations.count(a.internal_object())) in = true;
    if (in) mine.push_back(&c);
  }
  return mine;
}

/// The clip's [start, end]: its definition's, or its channels' key range.
void clipRange(const ClipDef& d, const std::vector<const Channel*>& mine, ClipData& clip) {
  float tmin = 1e30f, tmax = -1e30f;
  for (const Channel* c : mine) {
    tmin = std::min(tmin, c->curve.times.front());
    tmax = std::max(tmax, c->curve.times.back());
  }
  if (mine.empty()) tmin = tmax = 0.0f;
  clip.start = d.all ? tmin : d.start;
  clip.end = d.all ? tmax : (d.has_end ? d.end : std::max(tmax, d.start));
  if (clip.end < clip.start) clip.end = clip.start;
}

/// The times a node is sampled at: the union of its channels' key times (each
/// sorted; channels keyed at the same times, the usual case, add nothing),
/// plus dense samples inside curved segments. allStep: every segment steps.
Result<std::vector<float>> nodeTimes(Doc& doc, const std::string& nodeName, const std::vector<const Channel*>& nc, float rate,
                                     bool& allStep) {
  std::vector<float> times, merged, dense;
  allStep = true;
  for (const Channel* c : nc) {
    const Curve& cv = c->curve;
    if (!(cv.times.size() == times.size() && std::equal(cv.times.begin(), cv.times.end(), times.begin()))) {
      merged.clear();
      std::merge(times.begin(), times.end(), cv.times.begin(), cv.times.end(), std::back_inserter(merged));
      times.swap(merged);
    }
    for (std::size_t i = 0; i + 1 < cv.times.size(); ++i) {
      const Interp ki = cv.at(i);
      if (ki != Interp::step) allStep = false;
      if (ki != Interp::bezier && ki != Interp::hermite) continue;
      const float span = cv.times[i + 1] - cv.times[i];
      const std::size_t steps = std::min<std::size_t>(static_cast<std::size_t>(std::ceil(span * rate)), kMaxKeysPerNode + 1);
      for (std::size_t k = 1; k < steps && times.size() + dense.size() <= kMaxKeysPerNode; ++k)
        dense.push_back(cv.times[i] + span * static_cast<float>(k) / static_cast<float>(steps));
    }
    if (cv.times.size() == 1) allStep = false;
    if (times.size() + dense.size() > kMaxKeysPerNode) break;
  }
  if (times.size() + dense.size() > kMaxKeysPerNode)
    return doc.error(nc.front()->xml, Errc::invalid_data,
                     "the animation of node '" + nodeName + "' would bake to more than " + std::to_string(kMaxKeysPerNode) +
                         " keys (lower ImportOptions::bake_rate)");
  if (!dense.empty()) {
    times.insert(times.end(), dense.begin(), dense.end());
    std::sort(times.begin(), times.end());
  }
  times.erase(std::unique(times.begin(), times.end(), [](float a, float b) { return std::abs(a - b) <= 1e-6f; }), times.end());
  return times;
}

/// A node's whole transform stack evaluated at `times`, in engine space, as T/R/S tracks.
JointTrack sampleNode(const Doc& doc, const Scene& scene, const SkeletonData& skeleton, std::int32_t node,
                      const std::vector<const Channel*>& nc, const std::vector<float>& times, bool allStep) {
  JointTrack jt;
  jt.node = node;
  jt.name = skeleton.names[static_cast<std::size_t>(node)];
  const Interpolation ip = allStep ? Interpolation::step : Interpolation::linear;
  jt.translation.interpolation = jt.rotation.interpolation = jt.scale.interpolation = ip;
  std::vector<TransformOp> ops = scene.nodes[static_cast<std::size_t>(node)].ops;
  for (auto* track : {&jt.translation.times, &jt.rotation.times, &jt.scale.times}) track->reserve(times.size());
  jt.translation.values.reserve(times.size());
  jt.rotation.values.reserve(times.size());
  jt.scale.values.reserve(times.size());
  std::vector<std::size_t> cursors(nc.size(), 0);
  for (float t : times) {
    for (std::size_t k = 0; k < nc.size(); ++k) evaluate(nc[k]->curve, t, &ops[nc[k]->op].v[nc[k]->first], cursors[k]);
    mat4 m = composeOps(ops);
    m = glm::row(m, 3, vec4(0, 0, 0, 1));
    Trs trs = decompose(doc.matrix(m));
    if (!jt.rotation.values.empty() && glm::dot(jt.rotation.values.back(), trs.rotation) < 0.0f) trs.rotation = -trs.rotation;
    jt.translation.times.push_back(t);
    jt.translation.values.push_back(trs.translation);
    jt.rotation.times.push_back(t);
    jt.rotation.values.push_back(trs.rotation);
    jt.scale.times.push_back(t);
    jt.scale.values.push_back(trs.scale);
  }
  return jt;
}

/// One clip: a track per animated node, a weight track per animated morph weight.
Status bakeClip(Doc& doc, const Scene& scene, const SkeletonData& skeleton, const ClipDef& d,
                const std::vector<Channel>& channels, float rate, ModelAsset& asset) {
  ClipData clip;
  clip.name = d.name;
  const std::vector<const Channel*> mine = channelsOf(d, channels);
  clipRange(d, mine, clip);
  std::vector<std::int32_t> nodes;
  for (const Channel* c : mine) nodes.insert(nodes.end(), c->nodes.begin(), c->nodes.end());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (std::int32_t node : nodes) {
    std::vector<const Channel*> nc;
    for (const Channel* c : mine)
      if (std::binary_search(c->nodes.begin(), c->nodes.end(), node)) nc.push_back(c);
    bool allStep = true;
    auto times = nodeTimes(doc, skeleton.names[static_cast<std::size_t>(node)], nc, rate, allStep);
    if (!times) return times.error();
    clip.tracks.push_back(sampleNode(doc, scene, skeleton, node, nc, *times, allStep));
  }
  for (const Channel* c : mine) {
    if (c->morph_channel < 0) continue;
    bool seen = false;  // the first channel of a weight wins
    for (const WeightTrack& w : clip.weight_tracks) seen = seen || w.channel == c->morph_channel;
    if (!seen) clip.weight_tracks.push_back(bakeWeights(*c, asset.morph_channels, rate));
  }
  asset.clips.push_back(std::move(clip));
  return {};
}

}  // namespace

Status readAnimations(Doc& doc, const Scene& scene, const SkeletonData& skeleton, ModelAsset& asset) {
  std::vector<Channel> channels;
  OSSA_TRY(collectChannels(doc, scene, channels));
  if (channels.empty()) return {};
  auto defs = readClipDefs(doc);
  if (!defs) return defs.error();
  const float rate = doc.options->bake_rate > 0.0f && std::isfinite(doc.options->bake_rate) ? doc.options->bake_rate : 60.0f;
  for (const ClipDef& d : *defs) OSSA_TRY(bakeClip(doc, scene, skeleton, d, channels, rate, asset));
  return {};
}

}  // namespace ossa::collada
