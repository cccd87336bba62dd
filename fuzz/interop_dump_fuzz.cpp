// Fuzzes the readers of other codes' runs: LAMMPS/LIGGGHTS `dump custom` + `dump local`
// (interop_lammps_fuzz) or MercuryDPM NAME.data + NAME.fstat (interop_mercurydpm_fuzz, built
// with SIFT_FUZZ_MERCURYDPM). The input holds both files, split at the first line "@@"; for LAMMPS
// the first byte's low bit picks LIGGGHTS. They are written to a scratch folder and read frame
// by frame through to_frame, as `sift cg --from` does. Any bytes must give frames or a
// sift::ConfigError / sift::IoError with a one-line message; never a crash, a hang, an allocation
// from an untrusted count (libFuzzer's -rss_limit_mb catches those) or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "sift/coupling/interop/frame_source.hpp"
#include "sift/error.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("sift_interop_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const fs::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void one_line(std::string_view m) {
  if (m.find('\n') != std::string_view::npos || m.size() > 4000) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sift::coupling::interop;
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const auto cut = all.find("\n@@\n");
  const std::string_view first = all.substr(0, cut);
  const std::string_view second = cut == std::string_view::npos ? std::string_view() : all.substr(cut + 4);
  InteropConfig io;
  io.species = {{0, sift::small}, {1, sift::small}, {2, sift::large},
                {3, sift::base}};
  io.time_step = 0.001;
  try {
#ifdef SIFT_FUZZ_MERCURYDPM
    write(scratch() / "run.data", first);
    write(scratch() / "run.fstat", second);
    auto source = open_mercurydpm((scratch() / "run").string());
#else
    write(scratch() / "atoms.dump", first);
    write(scratch() / "pairs.dump", second);
    auto source = open_lammps(size > 0 && (data[0] & 1) ? Format::liggghts : Format::lammps,
                              {(scratch() / "atoms.dump").string()},
                              {(scratch() / "pairs.dump").string()}, io);
#endif
    RawFrame raw;
    int frames = 0;
    while (source->next(raw) && ++frames < 1000) to_frame(raw, io, Eigen::Vector3d(0.5, 0, -0.8));
  } catch (const sift::ConfigError& e) {
    one_line(e.what());
  } catch (const sift::IoError& e) {
    one_line(e.what());
  }
  return 0;
}
