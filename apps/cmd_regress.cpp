// edgetrack regress: scan2edge on recorded datasets, compared with golden CSVs
// within stated tolerances (docs/real_data.md). The cases are listed in a
// manifest (tests/data/regress.yaml); recordings that are not datasets (the
// real bags, PCD and JSON files under ../shared/data/real/) are imported on
// the fly into a temporary directory, never copied into the project.
#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "common/regress.hpp"
#include "edgetrack/control/config.hpp"
#include "edgetrack/import/importer.hpp"

namespace edgetrack::apps {
namespace {

namespace fs = std::filesystem;

struct RegressOptions {
  std::vector<std::string> datasets;
  std::string manifest = "tests/data/regress.yaml";
  std::string golden_dir = "tests/data/golden";
  bool update = false;
  bool keep = false;
  std::string config;  // perception YAML for the cases that name none
};

struct Case {
  std::string name;
  fs::path source;  // a dataset directory, or a recording to import
  bool is_dataset = false;
  importer::ImportOptions import;
  std::string config;  // perception YAML for scan2edge ("" = defaults)
  Tolerances tol;
};

bool is_dataset_dir(const fs::path& p) {
  return fs::is_directory(p) && fs::exists(p / "meta.yaml");
}

[[noreturn]] void bad(const std::string& manifest, const YAML::Node& n, const std::string& why) {
  throw std::runtime_error(manifest + ":" + std::to_string(n.Mark().line + 1) + ": " + why);
}

Tolerances read_tolerances(const YAML::Node& n, Tolerances t) {
  if (!n) return t;
  if (n["valid_flips"]) t.valid_flips = n["valid_flips"].as<std::size_t>();
  if (n["valid_flip_fraction"]) t.valid_flip_fraction = n["valid_flip_fraction"].as<double>();
  if (n["y_m"]) t.y = n["y_m"].as<double>();
  if (n["theta_deg"]) t.theta = control::deg2rad(n["theta_deg"].as<double>());
  if (n["curvature"]) t.curvature = n["curvature"].as<double>();
  if (n["ds_m"]) t.ds = n["ds_m"].as<double>();
  return t;
}

importer::ImportOptions read_import(const YAML::Node& n, const std::string& manifest) {
  importer::ImportOptions o;
  if (n["scan_topic"]) o.scan_topic = n["scan_topic"].as<std::string>();
  if (n["odom_topic"]) o.odom_topic = n["odom_topic"].as<std::string>();
  if (n["side"]) {
    const auto s = n["side"].as<std::string>();
    if (s != "left" && s != "right") bad(manifest, n["side"], "side must be left or right");
    o.side = s == "right" ? control::Side::Right : control::Side::Left;
  }
  if (n["y_d"]) o.y_d = n["y_d"].as<double>();
  if (n["sensor"]) o.sensor = data::sensor_kind_from_string(n["sensor"].as<std::string>());
  if (n["min_range"]) o.limits.min = n["min_range"].as<double>();
  if (n["max_range"]) o.limits.max = n["max_range"].as<double>();
  if (const YAML::Node p = n["sensor_pose"]) {
    if (!p.IsSequence() || p.size() != 6)
      bad(manifest, p, "sensor_pose must be [x, y, z, roll, pitch, yaw] (m, rad)");
    o.sensor_pose = data::Pose3{p[0].as<double>(), p[1].as<double>(), p[2].as<double>(),
                                p[3].as<double>(), p[4].as<double>(), p[5].as<double>()};
  }
  return o;
}

std::vector<Case> read_manifest(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  const fs::path base = fs::path(file).parent_path();
  const Tolerances defaults = read_tolerances(root["tolerances"], Tolerances{});
  std::vector<Case> cases;
  for (const YAML::Node& n : root["cases"]) {
    Case c;
    if (!n["name"]) bad(file, n, "a case needs a name");
    c.name = n["name"].as<std::string>();
    const bool has_dataset = static_cast<bool>(n["dataset"]),
               has_import = static_cast<bool>(n["import"]);
    if (has_dataset == has_import)
      bad(file, n, "case " + c.name + ": give exactly one of dataset: or import:");
    c.source =
        (base / (has_dataset ? n["dataset"] : n["import"]).as<std::string>()).lexically_normal();
    c.is_dataset = has_dataset;
    c.import = read_import(n, file);
    if (n["config"]) c.config = (base / n["config"].as<std::string>()).lexically_normal().string();
    c.tol = read_tolerances(n["tolerances"], defaults);
    cases.push_back(std::move(c));
  }
  if (cases.empty()) throw std::runtime_error(file + ": no cases");
  return cases;
}

// The cases to run: all of the manifest, or those named, or paths given.
std::vector<Case> select(const RegressOptions& o) {
  std::vector<Case> all = fs::exists(o.manifest) ? read_manifest(o.manifest) : std::vector<Case>{};
  if (o.datasets.empty()) {
    if (all.empty()) throw std::runtime_error("no DATASET given and no manifest at " + o.manifest);
    return all;
  }
  std::vector<Case> out;
  for (const auto& d : o.datasets) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const Case& c) { return c.name == d; });
    if (it != all.end()) {
      out.push_back(*it);
      continue;
    }
    if (!fs::exists(d))
      throw std::runtime_error(d + ": neither a case of " + o.manifest + " nor a path");
    Case c;
    c.source = fs::path(d).lexically_normal();
    c.name = (c.source.has_filename() ? c.source : c.source.parent_path()).stem().string();
    c.is_dataset = is_dataset_dir(c.source);
    out.push_back(std::move(c));
  }
  return out;
}

// Runs `edgetrack scan2edge` (this very executable) so that regress checks
// exactly what users run; its log goes to `log`.
void run_scan2edge(const fs::path& dataset, const fs::path& csv, const std::string& config,
                   const fs::path& log) {
  std::vector<std::string> args = {"edgetrack", "scan2edge", dataset.string(), "--out",
                                   csv.string()};
  if (!config.empty()) args.insert(args.end(), {"--config", config});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    throw std::runtime_error("scan2edge failed on " + dataset.string() + ":\n" + text);
  }
}

std::string mm(double v) { return fmt::format("{:.2f}", 1000.0 * v); }

// The temporary imports and outputs, removed on every exit path unless kept.
struct TempDir {
  fs::path path;
  bool keep = false;
  ~TempDir() {
    std::error_code ec;
    if (keep) {
      spdlog::info("regress: kept {}", path.string());
    } else {
      fs::remove_all(path, ec);
    }
  }
};

int run(const RegressOptions& o) {
  const std::vector<Case> cases = select(o);
  const TempDir scratch{fs::temp_directory_path() / fmt::format("edgetrack_regress_{}", getpid()),
                        o.keep};
  const fs::path& tmp = scratch.path;
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  if (o.update) fs::create_directories(o.golden_dir);
  spdlog::info("regress: {} cases, goldens in {}{}", cases.size(), o.golden_dir,
               o.update ? " (updating)" : "");
  std::vector<std::string> table;
  int failures = 0;
  for (const Case& c : cases) {
    fs::path dataset = c.source;
    if (!c.is_dataset) {
      dataset = tmp / c.name / "dataset";
      importer::import_recording(c.source.string(), dataset.string(), c.import);
    }
    const fs::path csv = tmp / c.name / "scan2edge.csv";
    fs::create_directories(csv.parent_path());
    run_scan2edge(dataset, csv, c.config.empty() ? o.config : c.config,
                  tmp / c.name / "scan2edge.log");
    const fs::path golden = fs::path(o.golden_dir) / (c.name + ".csv");
    const auto now = read_edge_csv(csv.string());
    std::string result;
    Comparison cmp;
    if (fs::exists(golden)) {
      cmp = compare(read_edge_csv(golden.string()), now, c.tol);
      result = cmp.pass ? "ok" : "REGRESSION: " + cmp.reason;
    } else {
      cmp.rows = now.size();
      for (const auto& r : now) cmp.valid += r.valid;
      result = "REGRESSION: no golden file";
    }
    if (o.update) {
      fs::copy_file(csv, golden, fs::copy_options::overwrite_existing);
      result = (cmp.pass ? "ok" : "updated (was " + result + ")");
    } else if (!cmp.pass) {
      ++failures;
    }
    table.push_back(fmt::format(
        "| {} | {} | {} -> {} | {} / {} | {} | {} | {:.3f} | {:.4f} | {} | {} |", c.name, cmp.rows,
        cmp.golden_valid, cmp.valid, cmp.flips, c.tol.allowed_flips(cmp.rows), mm(cmp.max_dy),
        mm(cmp.rms_dy), control::rad2deg(cmp.max_dtheta), cmp.max_dc, mm(cmp.max_dds), result));
    spdlog::info("regress: {}: {}", c.name, result);
  }
  std::printf(
      "\n| case | scans | valid (golden -> now) | flips / allowed | max dy [mm] | rms dy [mm] | "
      "max dtheta [deg] | max dc [1/m] | max d(ds) [mm] | result "
      "|\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& l : table) std::printf("%s\n", l.c_str());
  std::fflush(stdout);
  if (o.update) {
    spdlog::info("regress: goldens rewritten in {}; review with git diff and commit them",
                 o.golden_dir);
    return 0;
  }
  if (failures)
    spdlog::error("regress: {} of {} cases regressed (tolerances: docs/real_data.md)", failures,
                  cases.size());
  return failures ? 1 : 0;
}

}  // namespace

void register_regress(CLI::App& app) {
  auto o = std::make_shared<RegressOptions>();
  CLI::App* cmd = app.add_subcommand(
      "regress",
      "Run scan2edge on recorded datasets and compare with golden CSVs. Each DATASET is a case\n"
      "name of the manifest, a dataset directory or a recording (imported on the fly); none = "
      "every\n"
      "case of the manifest. Per scan, rows valid in both must agree within |dy| <= 5 mm,\n"
      "|dtheta| <= 0.2 deg, |dc| <= 0.01 1/m, |d(ds)| <= 5 mm, and the valid flag may flip on at "
      "most\n"
      "max(1, 1 %) of the scans (manifest 'tolerances:' overrides). Prints a table of what moved;\n"
      "exit code 1 on a regression. --update rewrites the goldens (after an intended change).");
  cmd->add_option("datasets", o->datasets, "Case names, dataset directories or recordings");
  cmd->add_option("--manifest", o->manifest, "Cases: sources, import options, tolerances")
      ->capture_default_str();
  cmd->add_option("--golden-dir", o->golden_dir, "Golden CSV directory (<case>.csv)")
      ->capture_default_str();
  cmd->add_flag("--update", o->update, "Rewrite the golden files from this run");
  cmd->add_option(
         "--config", o->config,
         "Perception YAML for every case without its own (try a change before committing it)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--keep", o->keep, "Keep the temporary imports and outputs (path in the log)");
  cmd->callback([o]() {
    const int rc = run(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace edgetrack::apps
