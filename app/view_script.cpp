#include "view_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "view_state.hpp"

namespace ossa::app {

Result<std::vector<ScriptEvent>> readScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(Errc::io, path + ": cannot read the script");
  std::vector<ScriptEvent> events;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    std::stringstream ss(text);
    std::string first;
    if (!(ss >> first) || first[0] == '#') continue;
    auto bad = [&](const std::string& why) {
      return makeError(Errc::invalid_argument, path + ":" + std::to_string(line_no) + ": " + why);
    };
    ScriptEvent e;
    e.line = line_no;
    try {
      std::size_t used = 0;
      e.at = std::stod(first, &used);
      if (used != first.size()) throw std::invalid_argument(first);
    } catch (const std::exception&) {
      return bad("expected SECONDS first, got '" + first + "'");
    }
    if (!std::isfinite(e.at) || e.at < 0.0) return bad("SECONDS must be >= 0");
    std::string verb;
    ss >> verb;
    if (verb == "key" || verb == "hold") {
      std::string name;
      if (!(ss >> name)) return bad(verb + " needs a key name");
      e.key = keyFromName(name);
      if (e.key < 0) return bad("unknown key '" + name + "' (GLFW names: SPACE, N, F12, LEFT, 1, KP_ADD...)");
      e.kind = verb == "key" ? ScriptEvent::Kind::key : ScriptEvent::Kind::hold;
      if (verb == "hold" && (!(ss >> e.duration) || !(e.duration > 0.0) || !std::isfinite(e.duration)))
        return bad("hold needs a duration in seconds > 0");
    } else if (verb == "char") {
      std::string c;
      if (!(ss >> c) || c.size() != 1) return bad("char needs one ASCII character");
      e.kind = ScriptEvent::Kind::character;
      e.character = static_cast<unsigned char>(c[0]);
    } else if (verb == "screenshot") {
      e.kind = ScriptEvent::Kind::screenshot;
    } else if (verb == "resize") {
      e.kind = ScriptEvent::Kind::resize;
      if (!(ss >> e.width >> e.height) || e.width < 1 || e.height < 1 || e.width > 16384 || e.height > 16384)
        return bad("resize needs W H in 1..16384");
    } else if (verb == "minimize") {
      e.kind = ScriptEvent::Kind::minimize;
    } else if (verb == "restore") {
      e.kind = ScriptEvent::Kind::restore;
    } else if (verb == "drop") {
      e.kind = ScriptEvent::Kind::drop;
      for (std::string f; ss >> f;) e.files.push_back(f);
      if (e.files.empty()) return bad("drop needs one or more files");
    } else {
      return bad("unknown event '" + verb + "' (key, hold, char, screenshot, resize, minimize, restore, drop)");
    }
    std::string extra;
    if (ss >> extra) return bad("unexpected '" + extra + "'");
    events.push_back(e);
  }
  std::stable_sort(events.begin(), events.end(), [](const ScriptEvent& a, const ScriptEvent& b) { return a.at < b.at; });
  return events;
}

}  // namespace ossa::app
