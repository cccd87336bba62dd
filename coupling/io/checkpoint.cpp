#include "sift/coupling/io/checkpoint.hpp"

#include <fmt/core.h>

#include <bit>
#include <filesystem>
#include <map>
#include <sstream>

#include "sift/coupling/io/durable_rename.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/error.hpp"

namespace sift::coupling {

namespace {

void write_ints(const h5::Group& g, const std::string& name, const std::vector<int>& v) {
  g.write(name, std::span<const std::int32_t>(v.data(), v.size()), h5::Dims{v.size()});
}

std::vector<int> read_ints(const h5::Group& g, const std::string& name) {
  const auto v = g.read_int64(name);
  return std::vector<int>(v.begin(), v.end());
}

}  // namespace

std::string checkpoint_path(const std::string& run_file_path) {
  return beside_run_file(run_file_path, ".ckpt.h5");
}

void write_checkpoint_file(const std::string& path, const std::string& case_toml,
                           const std::function<void(const h5::Group&)>& body) {
  const std::string tmp = path + ".tmp";
  try {
    h5::File f(tmp, h5::File::Mode::create_truncate);
    const h5::Group root = f.root();
    root.set_attr("case_toml", case_toml);
    body(root);
    // What the reader checks: a flipped bit in the state resumed silently into another run.
    root.set_attr("data_hash", static_cast<std::int64_t>(root.data_hash()));
    root.set_attr("complete", std::int64_t{1});
    f.flush();
    f.close();
    // On disk before it replaces the previous checkpoint (a crash right after the rename must
    // not leave an empty file under the checkpoint's name).
    durable_rename(tmp, path, "the checkpoint");
  } catch (...) {
    // The previous checkpoint stays as it was; the half-written one goes.
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void read_checkpoint_file(const std::string& path, std::string* case_toml,
                          const std::function<void(const h5::Group&)>& body,
                          const std::string& start_over) {
  h5::File f(path, h5::File::Mode::read_only);
  const h5::Group root = f.root();
  if (!root.has_attr("complete")) throw IoError(path, "/", "checkpoint is incomplete");
  // Checkpoints from before 2026-12-17 (evening) carry no hash and are read as they are.
  if (root.has_attr("data_hash") &&
      static_cast<std::uint64_t>(root.attr_int64("data_hash")) != root.data_hash())
    throw IoError(path, "/", "corrupted: its data no longer match the hash written with it "
                             "(a damaged disk or copy); " + start_over +
                             ", or resume from an intact copy");
  if (case_toml) *case_toml = root.attr_string("case_toml");
  body(root);
}

void write_checkpoint(const std::string& path, const dem::State& s, const std::string& case_toml,
                      const std::function<void(const h5::Group&)>& extra) {
  write_checkpoint_file(path, case_toml, [&](const h5::Group& root) {
    const h5::Group g = root.require_group("dem_state");
    g.set_attr("t", s.t);
    g.set_attr("step", static_cast<std::int64_t>(s.step));
    g.set_attr("rebuilds", static_cast<std::int64_t>(s.rebuilds));
    g.set_attr("threads", static_cast<std::int64_t>(s.threads));
    const std::uint64_t n = s.position.size() / 3;
    g.write("position", s.position, {n, 3});
    g.write("velocity", s.velocity, {n, 3});
    g.write("omega", s.omega, {n, 3});
    g.write("force", s.force, {n, 3});
    g.write("torque", s.torque, {n, 3});
    g.write("reference_position", s.reference_position, {s.reference_position.size() / 3, 3});
    write_ints(g, "order", s.order);
    g.write("flow_z", s.flow_z, {s.flow_z.size()});
    g.write("flow_vx", s.flow_vx, {s.flow_vx.size()});
    g.write("flow_vy", s.flow_vy, {s.flow_vy.size()});
    g.set_attr("flow_step", static_cast<std::int64_t>(s.flow_step));
    g.set_attr("skin", s.skin);
    write_ints(g, "spring_i", s.spring_i);
    write_ints(g, "spring_j", s.spring_j);
    g.write("spring", s.spring, {s.spring.size() / 3, 3});
    g.write("wall_spring", s.wall_spring, {s.wall_spring.size() / 3, 3});
    std::vector<std::int64_t> rng(s.rng.size());
    for (std::size_t k = 0; k < rng.size(); ++k) rng[k] = std::bit_cast<std::int64_t>(s.rng[k]);
    g.write("rng", std::span<const std::int64_t>(rng), h5::Dims{rng.size()});
    if (extra) extra(root);
  });
}

namespace {

// "table.key" -> "value" for every `key = value` line of a format_case text, under its
// [table] header.
std::map<std::string, std::string> case_entries(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line, table;
  auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return std::string();
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
  };
  while (std::getline(in, line)) {
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    if (l[0] == '[') {
      table = trim(l.substr(1, l.find(']') == std::string::npos ? std::string::npos : l.find(']') - 1));
      continue;
    }
    const auto eq = l.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(l.substr(0, eq));
    out[table.empty() ? key : table + "." + key] = trim(l.substr(eq + 1));
  }
  return out;
}

}  // namespace

std::string case_changes(const std::string& checkpoint_case, const std::string& current_case) {
  const auto was = case_entries(checkpoint_case), now = case_entries(current_case);
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  for (const auto& [key, value] : now) {
    const auto it = was.find(key);
    if (it == was.end())
      add(fmt::format("{} = {} (not in the checkpoint's case)", key, value));
    else if (it->second != value)
      add(fmt::format("{} = {} (the checkpoint's case: {})", key, value, it->second));
  }
  for (const auto& [key, value] : was)
    if (!now.count(key)) add(fmt::format("{} (the checkpoint's case: {}) is gone", key, value));
  return out;
}

dem::State read_checkpoint(const std::string& path, std::string* case_toml,
                           const std::function<void(const h5::Group&)>& extra,
                           const std::string& start_over) {
  dem::State s;
  read_checkpoint_file(path, case_toml, [&](const h5::Group& root) {
    if (!root.exists("dem_state"))
      throw IoError(path, "/dem_state", "not a checkpoint of sift's engine");
    const h5::Group g = root.open_group("dem_state");
    s.t = g.attr_double("t");
    s.step = g.attr_int64("step");
    s.rebuilds = g.attr_int64("rebuilds");
    s.threads = static_cast<int>(g.attr_int64("threads"));
    s.position = g.read_double("position");
    s.velocity = g.read_double("velocity");
    s.omega = g.read_double("omega");
    s.force = g.read_double("force");
    s.torque = g.read_double("torque");
    s.reference_position = g.read_double("reference_position");
    s.order = read_ints(g, "order");
    // Checkpoints written before the flow-referenced rebuild criterion have no reference flow:
    // they continue as built "now" with V = 0, which their reference positions satisfy (no
    // particle is more than skin/2 from them). Physics-equivalent, not bitwise the old engine.
    if (g.exists("flow_z")) {
      s.flow_z = g.read_double("flow_z");
      s.flow_vx = g.read_double("flow_vx");
      s.flow_vy = g.read_double("flow_vy");
      s.flow_step = g.attr_int64("flow_step");
    } else {
      s.flow_step = s.step;
    }
    // Checkpoints from before the adaptive skin were built with dem.skin (0: not stored).
    s.skin = g.has_attr("skin") ? g.attr_double("skin") : 0.0;
    s.spring_i = read_ints(g, "spring_i");
    s.spring_j = read_ints(g, "spring_j");
    s.spring = g.read_double("spring");
    s.wall_spring = g.read_double("wall_spring");
    const auto rng = g.read_int64("rng");
    if (rng.size() != s.rng.size()) throw IoError(path, "/dem_state/rng", "wrong size");
    for (std::size_t k = 0; k < rng.size(); ++k) s.rng[k] = std::bit_cast<std::uint64_t>(rng[k]);
    if (extra) extra(root);
  }, start_over);
  return s;
}

}  // namespace sift::coupling
