#include "sift/coupling/io/frames_writer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "sift/coupling/io/text_file.hpp"
#include "sift/error.hpp"

namespace sift::coupling {

namespace {

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& v, double scale) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) out[3 * i + a] = v[i][a] * scale;
  return out;
}

std::vector<Eigen::Vector3d> unflatten(const std::vector<double>& v, double scale) {
  std::vector<Eigen::Vector3d> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]) * scale;
  return out;
}

}  // namespace

std::string frame_name(long index) { return fmt::format("{:06d}", index); }

void write_frame(const h5::Group& root, long index, const cg::Frame& f,
                 const std::vector<Eigen::Vector3d>& omega, bool with_contacts, double length,
                 double time, double mass) {
  const h5::Group g = root.require_group("dem/frames/" + frame_name(index));
  const std::uint64_t n = f.size();
  const double velocity = length / time;
  g.set_attr("time", f.t * time);
  g.set_attr("area", f.area * length * length);
  g.set_attr("length_x", f.length_x * length);
  g.set_attr("length_y", f.length_y * length);
  g.write("position", flatten(f.position, length), {n, 3});
  g.write("velocity", flatten(f.velocity, velocity), {n, 3});
  g.write("omega", omega.empty() ? std::vector<double>(3 * n, 0.0) : flatten(omega, 1.0 / time), {n, 3});
  std::vector<double> r(f.radius), m(f.mass);
  for (double& x : r) x *= length;
  for (double& x : m) x *= mass;
  g.write("radius", r);
  g.write("mass", m);
  std::vector<std::int32_t> s(f.species.begin(), f.species.end());
  g.write("species", std::span<const std::int32_t>(s), {n});
  if (!with_contacts) return;
  const std::uint64_t mc = f.contacts.size();
  std::vector<std::int64_t> ci(mc), cj(mc);
  std::vector<double> force(3 * mc), point(3 * mc);
  const double force_scale = mass * length / (time * time);
  for (std::size_t k = 0; k < mc; ++k) {
    const auto& c = f.contacts[k];
    ci[k] = c.i;
    cj[k] = c.j;
    for (int a = 0; a < 3; ++a) {
      force[3 * k + a] = c.force[a] * force_scale;
      point[3 * k + a] = c.point[a] * length;
    }
  }
  const h5::Group cg = g.require_group("contacts");
  cg.set_attr("floor_wall_index", std::int64_t{cg::Contact::floor_wall});
  cg.write("i", std::span<const std::int64_t>(ci), {mc});
  cg.write("j", std::span<const std::int64_t>(cj), {mc});
  cg.write("force", force, {mc, 3});
  cg.write("contact_point", point, {mc, 3});
}

cg::Frame read_frame(const h5::Group& root, const std::string& name, double length, double time,
                 double mass) {
  const h5::Group g = root.open_group("dem/frames/" + name);
  cg::Frame f;
  f.t = g.attr_double("time") / time;
  f.area = g.attr_double("area") / (length * length);
  if (g.has_attr("length_x")) f.length_x = g.attr_double("length_x") / length;
  if (g.has_attr("length_y")) f.length_y = g.attr_double("length_y") / length;
  f.position = unflatten(g.read_double("position"), 1.0 / length);
  f.velocity = unflatten(g.read_double("velocity"), time / length);
  f.radius = g.read_double("radius");
  for (double& x : f.radius) x /= length;
  f.mass = g.read_double("mass");
  for (double& x : f.mass) x /= mass;
  const auto s = g.read_int64("species");
  f.species.assign(s.begin(), s.end());
  if (f.radius.size() != f.size() || f.mass.size() != f.size() || f.species.size() != f.size())
    throw IoError(g.file_path(), g.path(), "particle arrays of different lengths");
  if (g.exists("contacts")) {
    const h5::Group c = g.open_group("contacts");
    const auto ci = c.read_int64("i"), cj = c.read_int64("j");
    const auto force = unflatten(c.read_double("force"), time * time / (mass * length));
    const auto point = unflatten(c.read_double("contact_point"), 1.0 / length);
    if (cj.size() != ci.size() || force.size() != ci.size() || point.size() != ci.size())
      throw IoError(g.file_path(), c.path(), "contact arrays of different lengths");
    f.contacts.resize(ci.size());
    for (std::size_t k = 0; k < ci.size(); ++k)
      f.contacts[k] = cg::Contact{static_cast<int>(ci[k]), static_cast<int>(cj[k]), force[k], point[k]};
  }
  return f;
}

std::vector<std::string> frame_names(const h5::Group& root) {
  if (!root.exists("dem/frames")) return {};
  auto names = root.open_group("dem/frames").children();
  std::sort(names.begin(), names.end());
  return names;
}

void write_xdmf(const std::string& xdmf_path, const std::string& h5_path) {
  h5::File file(h5_path, h5::File::Mode::read_only);
  const h5::Group root = file.root();
  // The XDMF refers to the final file name (a .partial is renamed when complete).
  std::string ref = std::filesystem::path(h5_path).filename().string();
  if (ref.size() > 8 && ref.substr(ref.size() - 8) == ".partial") ref.resize(ref.size() - 8);
  std::string body;
  for (const auto& name : frame_names(root)) {
    const h5::Group g = root.open_group("dem/frames/" + name);
    const auto n = g.shape("position").front();
    const std::string base = ref + ":/dem/frames/" + name;
    body += fmt::format(
        "      <Grid Name=\"frame{0}\" GridType=\"Uniform\">\n"
        "        <Time Value=\"{1:.10g}\"/>\n"
        "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{2}\"/>\n"
        "        <Geometry GeometryType=\"XYZ\">\n"
        "          <DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{3}/position</DataItem>\n"
        "        </Geometry>\n"
        "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
        "          <DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{3}/velocity</DataItem>\n"
        "        </Attribute>\n"
        "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        "          <DataItem Dimensions=\"{2}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{3}/radius</DataItem>\n"
        "        </Attribute>\n"
        "        <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        "          <DataItem Dimensions=\"{2}\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">{3}/species</DataItem>\n"
        "        </Attribute>\n"
        "      </Grid>\n",
        name, g.attr_double("time"), n, base);
  }
  write_text_file(xdmf_path,
                  "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
                  "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
                      body + "    </Grid>\n  </Domain>\n</Xdmf>\n");
}

}  // namespace sift::coupling
