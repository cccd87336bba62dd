// Work-precision study of the continuum solver (DESIGN §9): for the exact cases A-D, every
// scheme and integrator, grids of 50 ... 12800 cells and tolerances 1e-4 ... 1e-10, the median
// wall time of >= 5 solves against the L1 error at the final time. Prints one line per
// measurement, writes docs/pde_work_precision.tsv (for scripts/plot_work_precision.py) and the
// pde_work_precision section of docs/performance.md.
//   pde_work_precision [--quick] [--scipy] [--reps N] [--budget-ms MS] [--write-docs]
// --quick (3 grids, one scheme, two tolerances, ~40 s) only prints; the committed table and TSV
// come from the full run with --write-docs (~7 minutes for sift's matrix, then about 4 for the
// SciPy comparison). --scipy runs only the comparison with the SciPy peer.
//
// The SciPy peer (bench/scipy_mol.py, run here with Debian's /usr/bin/python3): the same PDE by
// central finite volumes and solve_ivp's BDF with a tridiagonal Jacobian sparsity, as a SciPy
// user would write it. On cases C (Pe = 100 to the steady state, t = 5) and D' (Cole-Hopf,
// t = 0.1) both sides scan grids and tolerances, and for each L1 level the cheapest run of each
// side is compared: the ratio of their CPU times (thread CPU time here, process CPU time there,
// medians; CPU rather than wall time so that a loaded machine slows neither side's count).
// A series (case, scheme, integrator, rtol) stops refining once one solve takes longer than the
// budget (default 400 ms, 150 ms with --quick), which keeps sift's matrix under ten minutes.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "performance_doc.hpp"
#include "sift/continuum/solve.hpp"

using namespace sift::continuum;

namespace {

struct Case {
  std::string name;
  PdeParams params;
};

std::vector<Case> make_cases() {
  auto base = [](double D, double phi_l, InitialKind kind, double t) {
    PdeParams p;
    p.q = 1.0;
    p.h = 1.0;
    p.D = D;
    p.initial.kind = kind;
    p.initial.phi_large = phi_l;
    p.t_end = t;
    p.output_times = {t};
    return p;
  };
  return {
      {"A", base(0.0, 0.5, InitialKind::uniform, 0.5)},     // two shocks, before they meet
      {"B", base(0.0, 0.3, InitialKind::inverse, 1.2)},     // fan and curved shocks
      {"C", base(0.01, 0.5, InitialKind::uniform, 5.0)},    // Pe = 100 to steady state
      {"D", base(0.01, 0.4, InitialKind::uniform, 0.5)},    // Pe = 100 transient
  };
}

struct Measurement {
  std::string case_name, scheme, integrator;
  int cells;
  double rtol, l1, median_ms;
  long rhs;
};

double final_l1(const PdeParams& p, const PdeSolution& s) {
  const auto exact = p.t_end >= 5.0 && p.D > 0.0
                         ? ExactSolution(ExactModel::steady_diffusive, p.q, p.D, p.h, p.initial.phi_large)
                         : *exact_solution_for(p);
  return error_norms(s.row(s.nt() - 1), exact.cell_averages(Grid(p.h, p.cells), s.t.back())).l1;
}

Measurement measure(const std::string& name, const PdeParams& p, int reps) {
  std::vector<double> ms;
  PdeSolution s;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    s = solve(p);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const bool explicit_fixed = s.integrator == "arkode-erk-ssprk3";
  Measurement m{name, s.scheme, s.integrator, p.cells, explicit_fixed ? 0.0 : p.rtol,
                final_l1(p, s), ms[ms.size() / 2], s.rhs_evaluations};
  fmt::print("pde_work_precision case={} cells={} scheme={} integrator={} rtol={} l1={:.3e} "
             "median_ms={:.3f} rhs={}\n",
             m.case_name, m.cells, m.scheme, m.integrator,
             explicit_fixed ? std::string("fixed-cfl") : fmt::format("{:.0e}", m.rtol), m.l1,
             m.median_ms, m.rhs);
  std::fflush(stdout);
  return m;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// One side's run in the peer comparison: its settings, its L1 at t_end, its median CPU time.
struct PeerPoint {
  std::string method;  // "sift central", "scipy central FV", ...
  int cells = 0;
  double rtol = 0, l1 = 0, cpu_ms = 0;
};

double l1_at_end(const PdeParams& p, std::span<const double> phi) {
  const auto exact = p.t_end >= 5.0 ? ExactSolution(ExactModel::steady_diffusive, p.q, p.D, p.h,
                                                    p.initial.phi_large)
                                    : *exact_solution_for(p);
  return error_norms(phi, exact.cell_averages(Grid(p.h, p.cells), p.t_end)).l1;
}

PeerPoint sift_point(PdeParams p, int reps) {
  std::vector<double> ms;
  PdeSolution s;
  for (int r = 0; r < reps; ++r) {
    const double t0 = thread_cpu_ms();
    s = solve(p);
    ms.push_back(thread_cpu_ms() - t0);
  }
  std::sort(ms.begin(), ms.end());
  return {"sift " + s.scheme, p.cells, p.rtol, l1_at_end(p, s.row(s.nt() - 1)), ms[ms.size() / 2]};
}

// Runs bench/scipy_mol.py; nullopt (with the reason printed) when it cannot.
std::optional<PeerPoint> scipy_point(const PdeParams& p, int reps) {
  // Python's warnings go to stderr, which the bench shows only when the peer fails.
  const std::string cmd = fmt::format(
      "/usr/bin/python3 '{}/bench/scipy_mol.py' {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {:.3g} "
      "{:.3g} {}",
      SIFT_SOURCE_DIR, p.q, p.D, p.h, p.initial.phi_large, p.t_end, p.cells, p.rtol, p.atol, reps);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string text;
  char buf[65536];
  while (std::size_t k = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, k);
  if (pclose(pipe) != 0) {
    fmt::print("scipy peer failed ({}): {}\n", cmd, text.substr(0, 400));
    return std::nullopt;
  }
  const auto at = text.find("median_ms ");
  std::istringstream in(at == std::string::npos ? std::string() : text.substr(at));
  std::string word;
  double ms = 0;
  long nfev = 0;
  in >> word >> ms >> word >> nfev;
  std::vector<double> phi(p.cells);
  for (double& v : phi) in >> v;
  if (!in) {
    fmt::print("scipy peer: unreadable output: {}\n", text.substr(0, 400));
    return std::nullopt;
  }
  return PeerPoint{"scipy central FV", p.cells, p.rtol, l1_at_end(p, phi), ms};
}

// The SciPy comparison's markdown (empty when the peer cannot run).
std::string scipy_comparison(int reps, double budget_ms) {
  if (std::system("/usr/bin/python3 -c 'import scipy' >/dev/null 2>&1") != 0) {
    fmt::print("SciPy peer skipped: /usr/bin/python3 cannot import scipy (Debian python3-scipy)\n");
    return "";
  }
  struct PeerCase {
    std::string name;
    PdeParams params;
  };
  std::vector<PeerCase> cases = {{"C: Pe = 100, uniform 0.5, t = 5 (steady state)", make_cases()[2].params},
                                 {"D': Pe = 100, uniform 0.4, t = 0.1 (Cole-Hopf)", make_cases()[3].params}};
  cases[1].params.t_end = 0.1;
  cases[1].params.output_times = {0.1};
  const std::vector<int> grids = {50, 100, 200, 400, 800, 1600, 3200, 6400};
  const std::vector<double> tolerances = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  const std::vector<Scheme> sift_schemes = {Scheme::central4, Scheme::central,
                                            Scheme::godunov_muscl, Scheme::godunov_weno3};
  const double levels[] = {1e-4, 1e-5, 1e-6};
  std::string md = fmt::format(
      "sift against a SciPy method-of-lines solver at equal error (`bench/pde_work_precision "
      "--scipy`; SciPy: `bench/scipy_mol.py`, central finite volumes, solve_ivp BDF with the "
      "tridiagonal Jacobian sparsity; sift: CVODE BDF, its own banded Jacobian). Each side scans "
      "grids of 50-6400 cells and rtol 1e-3-1e-7 (atol = 1e-3 rtol); the cheapest run reaching "
      "each L1 level is listed, and sift's cheapest with SciPy's own discretisation (central), "
      "which isolates the integrator and the implementation. CPU milliseconds, median of {} "
      "solves.\n\n"
      "| case | L1 <= | sift: scheme / cells / rtol | sift ms | SciPy: cells / rtol | SciPy ms | "
      "SciPy / sift | sift central: cells / rtol, ms | SciPy / sift central |\n"
      "|---|---|---|---|---|---|---|---|---|\n",
      reps);
  for (const PeerCase& pc : cases) {
    std::vector<PeerPoint> sift_runs, scipy_runs;
    for (double tol : tolerances) {
      for (Scheme scheme : sift_schemes)
        for (int cells : grids) {
          PdeParams p = pc.params;
          p.scheme = scheme;
          p.limiter = Limiter::mc;
          p.integrator = Integrator::cvode;
          p.cells = cells;
          p.rtol = tol;
          p.atol = tol * 1e-3;
          const PeerPoint r = sift_point(p, reps);
          fmt::print("peer case={} side=sift scheme={} cells={} rtol={:.0e} l1={:.3e} cpu_ms={:.3f}\n",
                     pc.name.substr(0, 2), r.method, cells, tol, r.l1, r.cpu_ms);
          sift_runs.push_back(r);
          if (r.cpu_ms > budget_ms || r.l1 < 1e-7) break;
        }
      for (int cells : grids) {
        PdeParams p = pc.params;
        p.cells = cells;
        p.rtol = tol;
        p.atol = tol * 1e-3;
        const auto r = scipy_point(p, reps);
        if (!r) return "";
        fmt::print("peer case={} side=scipy cells={} rtol={:.0e} l1={:.3e} cpu_ms={:.3f}\n",
                   pc.name.substr(0, 2), cells, tol, r->l1, r->cpu_ms);
        std::fflush(stdout);
        scipy_runs.push_back(*r);
        if (r->cpu_ms > 4 * budget_ms || r->l1 < 1e-7) break;
      }
    }
    auto cheapest = [](const std::vector<PeerPoint>& runs, double level,
                       const std::string& method = "") -> const PeerPoint* {
      const PeerPoint* best = nullptr;
      for (const auto& r : runs)
        if (r.l1 <= level && (method.empty() || r.method == method) &&
            (!best || r.cpu_ms < best->cpu_ms))
          best = &r;
      return best;
    };
    for (double level : levels) {
      const PeerPoint* a = cheapest(sift_runs, level);
      const PeerPoint* b = cheapest(scipy_runs, level);
      const PeerPoint* c = cheapest(sift_runs, level, "sift central");
      md += fmt::format("| {} | {:.0e} | {} | {} | {} | {} | {} | {} | {} |\n", pc.name, level,
                        a ? fmt::format("{} / {} / {:.0e}", a->method.substr(5), a->cells, a->rtol) : "-",
                        a ? fmt::format("{:.2f}", a->cpu_ms) : "-",
                        b ? fmt::format("{} / {:.0e}", b->cells, b->rtol) : "-",
                        b ? fmt::format("{:.1f}", b->cpu_ms) : "-",
                        a && b ? fmt::format("**{:.1f}×**", b->cpu_ms / a->cpu_ms) : "-",
                        c ? fmt::format("{} / {:.0e}, {:.2f}", c->cells, c->rtol, c->cpu_ms) : "-",
                        c && b ? fmt::format("{:.1f}×", b->cpu_ms / c->cpu_ms) : "-");
    }
  }
  return md;
}

}  // namespace

int main(int argc, char** argv) {
  sift::bench::take_write_docs_flag(argc, argv);
  bool quick = false, scipy_only = false;
  int reps = 5;
  double budget_ms = -1.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--scipy")) scipy_only = true;
    else if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) reps = std::max(5, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--budget-ms") && i + 1 < argc) budget_ms = std::atof(argv[++i]);
    else {
      fmt::print(stderr, "usage: pde_work_precision [--quick] [--scipy] [--reps N>=5] [--budget-ms MS] [--write-docs]\n");
      return 2;
    }
  }
  if (budget_ms < 0) budget_ms = quick ? 150.0 : 400.0;
  if (scipy_only) {
    const std::string md = scipy_comparison(reps, budget_ms);
    if (!md.empty()) sift::bench::update_performance_section("pde_vs_scipy", md);
    return md.empty() ? 1 : 0;
  }
  const std::vector<int> grids = quick ? std::vector<int>{200, 800, 3200}
                                       : std::vector<int>{50, 100, 200, 400, 800, 1600, 3200, 6400, 12800};
  const std::vector<double> tolerances = quick ? std::vector<double>{1e-4, 1e-6}
                                               : std::vector<double>{1e-4, 1e-6, 1e-8, 1e-10};
  struct SchemeChoice {
    Scheme scheme;
    Limiter limiter;
  };
  const std::vector<SchemeChoice> schemes =
      quick ? std::vector<SchemeChoice>{{Scheme::godunov_muscl, Limiter::mc}}
            : std::vector<SchemeChoice>{{Scheme::godunov_muscl, Limiter::mc},
                                        {Scheme::godunov_muscl, Limiter::van_leer},
                                        {Scheme::godunov_muscl, Limiter::minmod},
                                        {Scheme::godunov_weno3, Limiter::mc},
                                        {Scheme::godunov_first_order, Limiter::mc},
                                        {Scheme::central, Limiter::mc},
                                        {Scheme::central4, Limiter::mc}};

  std::vector<Measurement> all;
  for (const Case& c : make_cases()) {
    const bool hyperbolic = c.params.D == 0.0;
    for (const SchemeChoice& sc : schemes) {
      if (hyperbolic && (sc.scheme == Scheme::central || sc.scheme == Scheme::central4))
        continue;  // unbounded without diffusion
      // Hyperbolic cases: the explicit SSP method (tolerance-free) and, for comparison, BDF.
      // Diffusive cases: BDF and IMEX; explicit diffusion would need dt ~ dz^2 / D.
      std::vector<std::pair<Integrator, double>> runs;
      if (hyperbolic) {
        runs.push_back({Integrator::erk, 0.0});
        runs.push_back({Integrator::cvode, 1e-6});
      } else {
        for (double tol : tolerances) runs.push_back({Integrator::cvode, tol});
        for (double tol : tolerances)  // CFL-bound: slow; central4 has no IMEX split
          if (tol >= 1e-6 && sc.scheme != Scheme::central4) runs.push_back({Integrator::arkode, tol});
      }
      for (const auto& [integrator, tol] : runs) {
        for (int cells : grids) {
          PdeParams p = c.params;
          p.scheme = sc.scheme;
          p.limiter = sc.limiter;
          p.integrator = integrator;
          p.cells = cells;
          p.rtol = tol > 0 ? tol : 1e-6;
          p.atol = p.rtol * 1e-3;
          const Measurement m = measure(c.name, p, reps);
          all.push_back(m);
          if (m.median_ms > budget_ms) break;
        }
      }
    }
  }

  // The targets of issue 3, on one core.
  std::vector<std::string> target_lines;
  {
    PdeParams p = make_cases()[2].params;
    for (int cells : {2400, 3200}) {
      p.cells = cells;
      p.integrator = Integrator::cvode;
      p.rtol = 1e-3;
      p.atol = 1e-6;
      const Measurement m = measure("C-target", p, std::max(reps, 7));
      target_lines.push_back(fmt::format("| C, Pe = 100, t = 5 | L1 <= 1e-6 in <= 50 ms | {} | {} rtol {:.0e} | {:.2e} | {:.1f} | {} |",
                                         cells, m.integrator, m.rtol, m.l1, m.median_ms,
                                         (m.l1 <= 1e-6 && m.median_ms <= 50.0) ? "met" : "not met"));
    }
    PdeParams a = make_cases()[0].params;
    for (int cells : {200, 400}) {
      a.cells = cells;
      const Measurement m = measure("A-target", a, std::max(reps, 7));
      target_lines.push_back(fmt::format("| A, t = 0.5 | L1 <= 2e-3 in <= 20 ms | {} | {} | {:.2e} | {:.1f} | {} |",
                                         cells, m.integrator, m.l1, m.median_ms,
                                         (m.l1 <= 2e-3 && m.median_ms <= 20.0) ? "met" : "not met"));
    }
  }

  if (quick) return 0;
  const std::string root = SIFT_SOURCE_DIR;
  if (sift::bench::write_docs()) {  // a tracked file: rewritten only when asked
    std::ofstream tsv(root + "/docs/pde_work_precision.tsv");
    tsv << "case\tscheme\tintegrator\trtol\tcells\tl1\tmedian_ms\trhs\n";
    for (const auto& m : all)
      tsv << m.case_name << '\t' << m.scheme << '\t' << m.integrator << '\t' << m.rtol << '\t' << m.cells
          << '\t' << m.l1 << '\t' << m.median_ms << '\t' << m.rhs << '\n';
  }

  // Markdown: the targets, then per case and method the cheapest run reaching each error level.
  std::string md = fmt::format(
      "Work-precision of the PDE solver ({} run, median of {} solves, a series stops refining "
      "after a solve over {:.0f} ms; one core of a shared, loaded 2-core machine: absolute times "
      "are noisy; `bench/pde_work_precision{}`). Plot: `docs/pde_work_precision.png`.\n\n",
      quick ? "quick" : "full", reps, budget_ms, quick ? " --quick" : "");
  md += "| target | goal | cells | integrator | L1 | median ms | verdict |\n|---|---|---|---|---|---|---|\n";
  for (const auto& l : target_lines) md += l + "\n";
  const double levels[] = {1e-3, 1e-4, 1e-5, 1e-6};
  md += "\nCheapest run reaching each L1 level (cells / rtol / ms):\n\n"
        "| case | scheme | integrator | L1 <= 1e-3 | L1 <= 1e-4 | L1 <= 1e-5 | L1 <= 1e-6 |\n"
        "|---|---|---|---|---|---|---|\n";
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<const Measurement*>> groups;
  for (const auto& m : all) groups[{m.case_name, m.scheme, m.integrator}].push_back(&m);
  for (const auto& [key, ms] : groups) {
    md += fmt::format("| {} | {} | {} |", std::get<0>(key), std::get<1>(key), std::get<2>(key));
    for (double level : levels) {
      const Measurement* best = nullptr;
      for (const auto* m : ms)
        if (m->l1 <= level && (!best || m->median_ms < best->median_ms)) best = m;
      md += best ? fmt::format(" {} / {} / {:.1f} |", best->cells,
                               best->rtol > 0 ? fmt::format("{:.0e}", best->rtol) : std::string("cfl"),
                               best->median_ms)
                 : std::string(" - |");
    }
    md += "\n";
  }
  sift::bench::update_performance_section("pde_work_precision", md);
  const std::string peer = scipy_comparison(reps, budget_ms);
  if (!peer.empty()) sift::bench::update_performance_section("pde_vs_scipy", peer);
  return 0;
}
