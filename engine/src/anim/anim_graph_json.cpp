#include "ossa/anim/anim_graph_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "anim/anim_graph_error.hpp"

namespace ossa {
namespace {

using json = nlohmann::json;
using anim_graph::at;
using Clips = std::vector<std::shared_ptr<const AnimationClip>>;

/// "a, b, c" from the first 20 names (then ", ...").
template <class Range, class Name>
std::string listNames(const Range& items, Name name) {
  std::string s;
  std::size_t n = 0;
  for (const auto& item : items) {
    if (n == 20) return s + ", ...";
    s += (n++ ? ", " : "") + std::string(name(item));
  }
  return s.empty() ? "none" : s;
}

std::string typeName(const json& j) { return j.is_number() ? "number" : j.type_name(); }

Status wrongType(const json& j, const std::string& ptr, const char* want) {
  return at(Errc::invalid_data, ptr, std::string("expected ") + want + ", not " + typeName(j));
}

/// `j` must be an object whose keys are all in `allowed`.
Status fields(const json& j, const std::string& ptr, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) return wrongType(j, ptr, "an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known)
      return at(Errc::invalid_data, ptr + "/" + it.key(),
                "unknown field '" + it.key() + "' (fields: " + listNames(allowed, [](const char* a) { return a; }) + ")");
  }
  return {};
}

const json* find(const json& o, const char* key) {
  auto it = o.find(key);
  return it == o.end() ? nullptr : &*it;
}

Status toFloat(const json& j, const std::string& ptr, float& out) {
  if (!j.is_number()) return wrongType(j, ptr, "a number");
  const double d = j.get<double>();
  if (!std::isfinite(d) || std::fabs(d) > FLT_MAX) return at(Errc::invalid_data, ptr, "not a finite number");
  out = static_cast<float>(d);
  return {};
}

Status number(const json& o, const std::string& ptr, const char* key, float& out, bool required = false) {
  const json* j = find(o, key);
  if (!j) return required ? at(Errc::invalid_data, ptr, std::string("missing '") + key + "'") : Status{};
  return toFloat(*j, ptr + "/" + key, out);
}

Status string(const json& o, const std::string& ptr, const char* key, std::string& out, bool required = false) {
  const json* j = find(o, key);
  if (!j) return required ? at(Errc::invalid_data, ptr, std::string("missing '") + key + "'") : Status{};
  if (!j->is_string()) return wrongType(*j, ptr + "/" + key, "a string");
  out = j->get<std::string>();
  if (out.empty() || out.size() > 256) return at(Errc::invalid_data, ptr + "/" + key, "a name of 1 to 256 characters");
  return {};
}

Status boolean(const json& o, const std::string& ptr, const char* key, bool& out) {
  const json* j = find(o, key);
  if (!j) return {};
  if (!j->is_boolean()) return wrongType(*j, ptr + "/" + key, "true or false");
  out = j->get<bool>();
  return {};
}

/// The array at o[key] (null when absent and not required), at most `most` long.
Status array(const json& o, const std::string& ptr, const char* key, std::size_t most, const json*& out,
             bool required = false) {
  out = find(o, key);
  if (!out) return required ? at(Errc::invalid_data, ptr, std::string("missing '") + key + "'") : Status{};
  if (!out->is_array()) return wrongType(*out, ptr + "/" + key, "an array");
  if (out->size() > most) return at(Errc::limit, ptr + "/" + key, "more than " + std::to_string(most) + " entries");
  return {};
}

struct Reader {
  const Clips& clips;
  const SkeletonData& skeleton;
  AnimGraph graph;

  Status parameterIndex(const json& o, const std::string& ptr, const char* key, std::int32_t& out, bool required);
  Status parameterRef(const json& j, const std::string& ptr, std::int32_t& out) const;
  Status clip(const json& j, const std::string& ptr, std::shared_ptr<const AnimationClip>& out) const;
  Status points(const json& blend, const std::string& ptr, GraphMotion& m) const;
  Status blend(const json& j, const std::string& ptr, GraphMotion& m);
  Status motion(const json& o, const std::string& ptr, GraphMotion& m);
  Status mask(const json& j, const std::string& ptr, std::vector<float>& out) const;
  Status layer(const json& j, const std::string& ptr, GraphLayer& l);
  Status parameters(const json& doc);
  Status states(const json& doc);
  Status transition(const json& j, const std::string& ptr, GraphTransition& t);
  Status document(const json& doc);
};

Status Reader::parameterRef(const json& j, const std::string& ptr, std::int32_t& out) const {
  if (!j.is_string()) return wrongType(j, ptr, "a parameter name");
  const std::string name = j.get<std::string>();
  out = findParameter(graph, name);
  if (out >= 0) return {};
  return at(Errc::not_found, ptr,
            "no parameter named '" + name + "' (parameters: " +
                listNames(graph.parameters, [](const GraphParameter& p) { return p.name; }) + ")");
}

Status Reader::parameterIndex(const json& o, const std::string& ptr, const char* key, std::int32_t& out,
                              bool required) {
  const json* j = find(o, key);
  if (!j) return required ? at(Errc::invalid_data, ptr, std::string("missing '") + key + "'") : Status{};
  return parameterRef(*j, ptr + "/" + key, out);
}

Status Reader::clip(const json& j, const std::string& ptr, std::shared_ptr<const AnimationClip>& out) const {
  if (!j.is_string()) return wrongType(j, ptr, "a clip name");
  const std::string name = j.get<std::string>();
  for (const auto& c : clips)
    if (c && c->name() == name) {
      out = c;
      return {};
    }
  return at(Errc::not_found, ptr,
            "no clip named '" + name + "' (clips: " +
                listNames(clips, [](const std::shared_ptr<const AnimationClip>& c) { return c ? c->name() : ""; }) + ")");
}

Status Reader::points(const json& blend, const std::string& ptr, GraphMotion& m) const {
  const json* pts = nullptr;
  OSSA_TRY(array(blend, ptr, "points", kMaxBlendPoints, pts, true));
  for (std::size_t i = 0; i < pts->size(); ++i) {
    const json& p = (*pts)[i];
    const std::string pp = ptr + "/points/" + std::to_string(i);
    OSSA_TRY(fields(p, pp, {"clip", "at", "rate"}));
    BlendPoint point;
    const json* c = find(p, "clip");
    if (!c) return at(Errc::invalid_data, pp, "missing 'clip'");
    OSSA_TRY(clip(*c, pp + "/clip", point.clip));
    OSSA_TRY(number(p, pp, "rate", point.rate));
    const json* a = find(p, "at");
    if (!a) return at(Errc::invalid_data, pp, "missing 'at'");
    if (m.kind == MotionKind::blend1d) {
      OSSA_TRY(toFloat(*a, pp + "/at", point.at.x));
    } else {
      if (!a->is_array() || a->size() != 2) return wrongType(*a, pp + "/at", "an array of two numbers");
      OSSA_TRY(toFloat((*a)[0], pp + "/at/0", point.at.x));
      OSSA_TRY(toFloat((*a)[1], pp + "/at/1", point.at.y));
    }
    m.points.push_back(std::move(point));
  }
  return {};
}

Status Reader::blend(const json& j, const std::string& ptr, GraphMotion& m) {
  if (m.kind == MotionKind::blend1d) {
    OSSA_TRY(fields(j, ptr, {"parameter", "points"}));
    OSSA_TRY(parameterIndex(j, ptr, "parameter", m.parameters[0], true));
    return points(j, ptr, m);
  }
  OSSA_TRY(fields(j, ptr, {"parameters", "points", "triangles"}));
  const json* axes = nullptr;
  OSSA_TRY(array(j, ptr, "parameters", 2, axes, true));
  if (axes->size() != 2) return at(Errc::invalid_data, ptr + "/parameters", "expected two parameter names");
  OSSA_TRY(parameterRef((*axes)[0], ptr + "/parameters/0", m.parameters[0]));
  OSSA_TRY(parameterRef((*axes)[1], ptr + "/parameters/1", m.parameters[1]));
  OSSA_TRY(points(j, ptr, m));
  const json* tris = nullptr;
  OSSA_TRY(array(j, ptr, "triangles", 4 * kMaxBlendPoints, tris));
  for (std::size_t t = 0; tris && t < tris->size(); ++t) {
    const json& tri = (*tris)[t];
    const std::string tp = ptr + "/triangles/" + std::to_string(t);
    if (!tri.is_array() || tri.size() != 3) return wrongType(tri, tp, "an array of three point indices");
    anim::BlendTriangle out{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!tri[k].is_number_unsigned()) return wrongType(tri[k], tp + "/" + std::to_string(k), "a point index");
      out[k] = static_cast<std::uint32_t>(std::min<std::uint64_t>(tri[k].get<std::uint64_t>(), UINT32_MAX));
    }
    m.triangles.push_back(out);
  }
  return {};
}

/// The one motion key of a state or layer object (clip, blend1d or blend2d) and its loop flag.
Status Reader::motion(const json& o, const std::string& ptr, GraphMotion& m) {
  int found = 0;
  for (MotionKind k : {MotionKind::clip, MotionKind::blend1d, MotionKind::blend2d})
    if (find(o, anim_graph::motionKey(k))) m.kind = k, ++found;
  if (found != 1) return at(Errc::invalid_data, ptr, "needs exactly one of 'clip', 'blend1d' and 'blend2d'");
  OSSA_TRY(boolean(o, ptr, "loop", m.loop));
  const std::string mp = ptr + "/" + anim_graph::motionKey(m.kind);
  const json& j = *find(o, anim_graph::motionKey(m.kind));
  if (m.kind != MotionKind::clip) return blend(j, mp, m);
  m.points.emplace_back();
  return clip(j, mp, m.points[0].clip);
}

/// Each named joint and all below it at 1, the rest at 0.
Status Reader::mask(const json& j, const std::string& ptr, std::vector<float>& out) const {
  const json names = j.is_string() ? json::array({j}) : j;
  if (!names.is_array() || names.empty()) return wrongType(j, ptr, "a joint name or an array of them");
  std::vector<std::uint8_t> chosen(skeleton.size(), 0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string np = j.is_string() ? ptr : ptr + "/" + std::to_string(i);
    if (!names[i].is_string()) return wrongType(names[i], np, "a joint name");
    const std::string name = names[i].get<std::string>();
    const int joint = skeleton.find(name);
    if (joint < 0)
      return at(Errc::not_found, np,
                "no joint named '" + name + "' (joints: " + listNames(skeleton.names, [](const std::string& s) { return s; }) + ")");
    chosen[static_cast<std::size_t>(joint)] = 1;
  }
  out.assign(skeleton.size(), 0.0f);
  for (std::size_t i = 0; i < skeleton.size(); ++i)
    for (std::int32_t k = static_cast<std::int32_t>(i), depth = 0; k >= 0 && depth <= static_cast<std::int32_t>(skeleton.size());
         k = skeleton.parents[static_cast<std::size_t>(k)], ++depth)
      if (chosen[static_cast<std::size_t>(k)]) out[i] = 1.0f;
  return {};
}

Status Reader::layer(const json& j, const std::string& ptr, GraphLayer& l) {
  OSSA_TRY(fields(j, ptr, {"clip", "blend1d", "blend2d", "loop", "weight", "weight_parameter", "mode", "mask"}));
  OSSA_TRY(motion(j, ptr, l.motion));
  OSSA_TRY(number(j, ptr, "weight", l.weight));
  OSSA_TRY(parameterIndex(j, ptr, "weight_parameter", l.weight_parameter, false));
  std::string mode = "override";
  OSSA_TRY(string(j, ptr, "mode", mode));
  if (mode != "override" && mode != "additive")
    return at(Errc::invalid_data, ptr + "/mode", "mode '" + mode + "' is neither 'override' nor 'additive'");
  l.mode = mode == "override" ? LayerMode::override : LayerMode::additive;
  if (const json* m = find(j, "mask")) OSSA_TRY(mask(*m, ptr + "/mask", l.mask));
  return {};
}

Status Reader::parameters(const json& doc) {
  const json* params = nullptr;
  OSSA_TRY(array(doc, "", "parameters", kMaxGraphParameters, params));
  for (std::size_t i = 0; params && i < params->size(); ++i) {
    const json& p = (*params)[i];
    const std::string pp = "/parameters/" + std::to_string(i);
    OSSA_TRY(fields(p, pp, {"name", "min", "max", "default"}));
    GraphParameter out;
    OSSA_TRY(string(p, pp, "name", out.name, true));
    OSSA_TRY(number(p, pp, "min", out.min, true));
    OSSA_TRY(number(p, pp, "max", out.max, true));
    out.default_value = out.min;
    OSSA_TRY(number(p, pp, "default", out.default_value));
    graph.parameters.push_back(std::move(out));
  }
  return {};
}

Status Reader::states(const json& doc) {
  const json* states = nullptr;
  OSSA_TRY(array(doc, "", "states", kMaxGraphStates, states, true));
  for (std::size_t i = 0; i < states->size(); ++i) {
    const json& s = (*states)[i];
    const std::string sp = "/states/" + std::to_string(i);
    OSSA_TRY(fields(s, sp, {"name", "clip", "blend1d", "blend2d", "loop", "layers"}));
    GraphState out;
    OSSA_TRY(string(s, sp, "name", out.name, true));
    OSSA_TRY(motion(s, sp, out.motion));
    const json* layers = nullptr;
    OSSA_TRY(array(s, sp, "layers", kMaxStateLayers, layers));
    for (std::size_t l = 0; layers && l < layers->size(); ++l) {
      out.layers.emplace_back();
      OSSA_TRY(layer((*layers)[l], sp + "/layers/" + std::to_string(l), out.layers.back()));
    }
    graph.states.push_back(std::move(out));
  }
  return {};
}

Status stateIndex(const AnimGraph& g, const json& o, const std::string& ptr, const char* key, std::int32_t& out) {
  std::string name;
  OSSA_TRY(string(o, ptr, key, name, true));
  if (name == "*" && std::string_view(key) == "from") {
    out = -1;
    return {};
  }
  out = findState(g, name);
  if (out >= 0) return {};
  return at(Errc::not_found, ptr + "/" + key,
            "no state named '" + name + "' (states: " + listNames(g.states, [](const GraphState& s) { return s.name; }) + ")");
}

Status Reader::transition(const json& j, const std::string& ptr, GraphTransition& t) {
  OSSA_TRY(fields(j, ptr, {"from", "to", "conditions", "at_end", "duration", "sync"}));
  OSSA_TRY(stateIndex(graph, j, ptr, "from", t.from));
  OSSA_TRY(stateIndex(graph, j, ptr, "to", t.to));
  OSSA_TRY(boolean(j, ptr, "at_end", t.at_end));
  OSSA_TRY(boolean(j, ptr, "sync", t.sync));
  OSSA_TRY(number(j, ptr, "duration", t.duration));
  const json* conds = nullptr;
  OSSA_TRY(array(j, ptr, "conditions", kMaxConditions, conds));
  static constexpr std::pair<const char*, CompareOp> kOps[] = {
      {">", CompareOp::greater},        {"<", CompareOp::less},  {">=", CompareOp::greater_equal},
      {"<=", CompareOp::less_equal},    {"==", CompareOp::equal}, {"!=", CompareOp::not_equal}};
  for (std::size_t c = 0; conds && c < conds->size(); ++c) {
    const json& cj = (*conds)[c];
    const std::string cp = ptr + "/conditions/" + std::to_string(c);
    OSSA_TRY(fields(cj, cp, {"parameter", "op", "value"}));
    GraphCondition out;
    OSSA_TRY(parameterIndex(cj, cp, "parameter", out.parameter, true));
    std::string op;
    OSSA_TRY(string(cj, cp, "op", op, true));
    const auto* it = std::find_if(std::begin(kOps), std::end(kOps), [&](const auto& k) { return op == k.first; });
    if (it == std::end(kOps)) return at(Errc::invalid_data, cp + "/op", "op '" + op + "' is none of > < >= <= == !=");
    out.op = it->second;
    OSSA_TRY(number(cj, cp, "value", out.value, true));
    t.conditions.push_back(out);
  }
  return {};
}

Status Reader::document(const json& doc) {
  OSSA_TRY(fields(doc, "", {"version", "parameters", "states", "transitions", "initial"}));
  float version = 1.0f;
  OSSA_TRY(number(doc, "", "version", version));
  if (version != 1.0f) return at(Errc::unsupported, "/version", "only version 1 is known");
  graph.joint_count = skeleton.size();
  OSSA_TRY(parameters(doc));
  OSSA_TRY(states(doc));
  if (find(doc, "initial")) OSSA_TRY(stateIndex(graph, doc, "", "initial", graph.initial));
  const json* transitions = nullptr;
  OSSA_TRY(array(doc, "", "transitions", kMaxGraphTransitions, transitions));
  for (std::size_t i = 0; transitions && i < transitions->size(); ++i) {
    graph.transitions.emplace_back();
    OSSA_TRY(transition((*transitions)[i], "/transitions/" + std::to_string(i), graph.transitions.back()));
  }
  return finalizeAnimGraph(graph);
}

/// The syntax error of nlohmann's parser as one Error with the line.
Error syntaxError(std::string_view text, const json::parse_error& e) {
  const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
  int line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i + 1 < byte; ++i) {
    if (text[i] == '\n') ++line, column = 1;
    else ++column;
  }
  std::string what = e.what();
  const std::size_t colon = what.find(": ");
  if (colon != std::string::npos) what = what.substr(colon + 2);
  Error err = makeError(Errc::parse, what + " (column " + std::to_string(column) + ")");
  err.line = line;
  return err;
}

/// Another error of nlohmann's parser ("number overflow parsing '1e999'"), with the
/// line of the quoted text when it names some.
Error otherError(std::string_view text, const json::exception& e) {
  std::string what = e.what();  // "[json.exception.KIND.ID] message"
  if (const std::size_t b = what.find("] "); b != std::string::npos) what = what.substr(b + 2);
  Error err = makeError(Errc::parse, what);
  const std::size_t q1 = what.find('\''), q2 = what.rfind('\'');
  if (q1 != std::string::npos && q2 > q1 + 1) {
    const std::size_t at_byte = text.find(std::string_view(what).substr(q1 + 1, q2 - q1 - 1));
    if (at_byte != std::string_view::npos)
      err.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at_byte), '\n'));
  }
  return err;
}

}  // namespace

Result<std::shared_ptr<const AnimGraph>> parseAnimGraph(std::string_view text, std::string_view name,
                                                        const Clips& clips, const SkeletonData& skeleton) {
  Error err;
  if (text.size() > kMaxGraphTextBytes) {
    err = at(Errc::limit, "", "larger than " + std::to_string(kMaxGraphTextBytes) + " bytes");
  } else {
    json doc;
    try {
      doc = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
      err = syntaxError(text, e);
      err.file = name;
      return err;
    } catch (const json::exception& e) {  // a number out of range, ...
      err = otherError(text, e);
      err.file = name;
      return err;
    }
    Reader reader{clips, skeleton, {}};
    Status s = reader.document(doc);
    if (s.ok()) return std::shared_ptr<const AnimGraph>(std::make_shared<AnimGraph>(std::move(reader.graph)));
    err = std::move(s.error());
  }
  err.file = name;
  return err;
}

Result<std::shared_ptr<const AnimGraph>> loadAnimGraph(const std::filesystem::path& path, const Clips& clips,
                                                       const SkeletonData& skeleton) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec)) {
    Error e = makeError(Errc::io, "cannot read the file");
    e.file = path.string();
    return e;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  return parseAnimGraph(buf.str(), path.string(), clips, skeleton);
}

}  // namespace ossa
