// inchm: the command-line front end. Parse, build, run, map failures to exit codes.
//   inchm run SCENE.toml [--out DIR] [--set key.path=value]... [--threads N] [--restart FILE] [--quiet]
//   inchm check SCENE.toml [--set key.path=value]... [--contracts]
//   inchm keys [--markdown]
#include <cstdlib>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "core/communicator.hpp"
#include "core/errors.hpp"
#include "core/fpe.hpp"
#include "inchm_revision.hpp"
#include "scene/scene.hpp"
#include "shape/weights_lanes.hpp"
#include "sim/driver.hpp"
#include "sim/events.hpp"
#include "sim/simulation.hpp"

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  inchm run SCENE.toml [--out DIR] [--set key.path=value]... [--threads N] [--restart SNAPSHOT.h5 | "
    "--initial-state FILE.h5] [--quiet]\n"
    "  inchm check SCENE.toml [--set key.path=value]... [--contracts]\n"
    "  inchm keys [--markdown]      the scene reference (all blocks and keys)\n"
    "  inchm --version\n";

struct CommandLine {
  std::string command, scene;
  std::vector<std::string> overrides;
  inchm::RunOptions run;
  bool contracts = false;  ///< check: print each stage's contract
};

CommandLine parse(int argc, char** argv) {
  const inchm::SourceLocation cli{"command line", 0, 0};
  if (argc < 2) throw inchm::InputError(cli, std::string("missing command\n") + kUsage);
  CommandLine c;
  c.command = argv[1];
  if (c.command != "run" && c.command != "check" && c.command != "keys")
    throw inchm::InputError(cli, "unknown command '" + c.command + "'\n" + kUsage);
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&](const std::string& flag) -> std::string {
      if (k + 1 >= argc) throw inchm::InputError(cli, flag + " expects a value");
      const std::string next = argv[k + 1];
      if (next.rfind("--", 0) == 0)
        throw inchm::InputError(cli, flag + " expects a value, got the option '" + next + "'");
      return argv[++k];
    };
    if (a == "--set") c.overrides.push_back(value(a));
    else if (a.rfind("--set=", 0) == 0) c.overrides.push_back(a.substr(6));
    else if (a == "--out" && c.command == "run") c.run.out_dir = value(a);
    else if (a == "--restart" && c.command == "run") c.run.restart_file = value(a);
    else if (a == "--initial-state" && c.command == "run") c.run.initial_state = value(a);
    else if (a == "--quiet" && c.command == "run") c.run.quiet = true;
    else if (a == "--markdown" && c.command == "keys") continue;
    else if (a == "--contracts" && c.command == "check") c.contracts = true;
    else if (a == "--threads" && c.command == "run") {
      const std::string v = value(a);
      try {
        std::size_t used = 0;
        c.run.threads = std::stoi(v, &used);
        if (used != v.size() || c.run.threads < 1) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw inchm::InputError(cli, "--threads expects a positive integer, got '" + v + "'");
      }
    } else if (!a.empty() && a[0] == '-') {
      throw inchm::InputError(cli, "unknown option '" + a + "' for '" + c.command + "'\n" + kUsage);
    } else if (c.scene.empty() && c.command != "keys") {
      c.scene = a;
    } else {
      throw inchm::InputError(cli, "unexpected argument '" + a + "'\n" + kUsage);
    }
  }
  if (!c.run.restart_file.empty() && !c.run.initial_state.empty())
    throw inchm::InputError(cli, "give --restart or --initial-state, not both");
  if (c.command != "keys" && c.scene.empty())
    throw inchm::InputError(cli, "missing SCENE.toml\n" + std::string(kUsage));
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  {  // INCHM_TRAP_FPE=1 (core/fpe.hpp): first, before OpenMP starts its threads
    std::string command_line = "inchm";
    for (int k = 1; k < argc; ++k) command_line += std::string(" ") + argv[k];
    inchm::enable_fpe_traps_if_requested(command_line);
  }
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return inchm::kExitOk;
  }
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "inchm " << INCHM_VERSION << " (" << INCHM_GIT_REVISION << ")"
              << (inchm::built_with_mpi() ? " with MPI" : "") << "\n";
    return inchm::kExitOk;
  }
  // An INCHM_MPI build under mpirun: every rank runs the same command; the root speaks. Every
  // rank reads the same scene and command line, so bad input fails on all of them alike.
  inchm::MpiSession mpi(argc, argv);
  const inchm::Communicator comm = mpi.communicator();
  const bool root = comm.is_root();
  // A failure on one rank alone (out of memory, an unexpected error) would leave the others
  // waiting in a collective: it stops them all.
  auto alone = [&](int code) {
    if (comm.distributed()) inchm::MpiSession::abort_all(code);
    return code;
  };
  try {
    // INCHM_SIMD=auto|avx3|avx2|sse4|ssse3|scalar|baseline: the best SIMD target the kernels may
    // use (default auto: the best this machine has); every target gives the same bits.
    if (const char* simd = std::getenv("INCHM_SIMD"); simd && *simd && !inchm::select_simd_target(simd)) {
      std::string known;
      for (const auto& t : inchm::simd_targets_available()) known += " " + t;
      throw inchm::InputError({"environment", 0, 0}, std::string("INCHM_SIMD='") + simd +
                                                         "' names no SIMD target of this build; expected auto, "
                                                         "baseline or one of:" +
                                                         known);
    }
    const CommandLine c = parse(argc, argv);
    if (c.command == "keys") {
      std::cout << inchm::scene::scene_reference_markdown();
      return inchm::kExitOk;
    }
    const inchm::scene::Scene scene = inchm::scene::load_scene(c.scene, c.overrides);
    if (root)
      for (const auto& w : scene.warnings) std::cerr << w.text() << "\n";
    if (c.command == "check") {
      inchm::Simulation sim(scene);
      inchm::seed_particles(sim);
      (void)inchm::scene_events(sim);  // [[events]] naming keys or processes this scene lacks
      std::string processes;
      for (const auto& name : sim.process_names) processes += " " + name;
      std::cout << scene.effective_toml() << "\n# particles: " << sim.particles.size()
                << "\n# processes:" << (processes.empty() ? " none" : processes) << "\n# step plan:\n";
      const std::string plan = inchm::describe(sim.plan, c.contracts);
      std::string line;
      for (char ch : plan) {
        line += ch;
        if (ch == '\n') std::cout << "#   " << line, line.clear();
      }
      return inchm::kExitOk;
    }
    auto options = c.run;
    options.comm = comm;
    return inchm::run_scene(scene, options);
  } catch (const inchm::InputError& e) {
    if (root) std::cerr << e.what() << "\n";
    return inchm::kExitBadInput;
  } catch (const inchm::NumericalFailure& e) {
    if (root) std::cerr << "error: numerical failure: " << e.what() << "\n";
    return inchm::kExitNumericalFailure;
  } catch (const std::bad_alloc&) {
    // The grid is checked against the memory available when the scene is read; what is left
    // (particles, output buffers) ends here, still as bad input: the scene asks for too much.
    std::cerr << "error: out of memory: the scene needs more memory than this machine could give (use a larger "
                 "grid.cell, fewer particles per cell or a smaller domain)\n";
    return alone(inchm::kExitBadInput);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return alone(1);
  }
}
