// famcbench bdrate ANCHOR.csv TEST.csv: Bjøntegaard delta rate and quality
// of one RD curve against another (DESIGN.md §8, bench/runner/bdrate.h).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/cli/commands.h"
#include "bench/runner/bdrate.h"
#include "bench/runner/curve.h"
#include "bench/runner/json_text.h"

namespace famc::cli {
namespace {

struct BdrateArgs {
  std::string anchor;
  std::string test;
  bool error = false;
  bool quality = false;
  std::vector<std::string> methods;
  double min_overlap = BdOptions{}.warn_overlap_below;
  bool json = false;
};

std::string Fixed(double v, const char* fmt) {
  if (v != v) return "n/a";  // NaN: BD-quality undefined (warned)
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// A value column read the wrong way round makes every fit refuse the curves
// as non-monotone, which is true but does not name the cure. This fires only
// then: both curves move strictly against the chosen kind (and, for --error,
// every value is > 0), so the command would fail anyway and the other kind
// would pass that check.
Status CheckValueKind(const BdrateArgs& args, std::span<const RdPoint> anchor, std::span<const RdPoint> test,
                      ValueKind kind) {
  const int a = ValueTrend(anchor), t = ValueTrend(test);
  const std::string both = args.anchor + " and " + args.test + ": on both curves the value ";
  auto positive = [](std::span<const RdPoint> c) {
    return std::all_of(c.begin(), c.end(), [](const RdPoint& p) { return p.value > 0; });
  };
  if (kind == ValueKind::kQuality && a < 0 && t < 0 && positive(anchor) && positive(test)) {
    return InvalidArgumentError(both +
                                "falls as the rate rises, as an error does (KG, RMSE, Da: lower is better), but " +
                                (args.quality ? "--quality reads" : "without --error famcbench reads") +
                                " the value column as a quality (higher is better): " +
                                (args.quality ? "use --error instead of --quality" : "add --error"));
  }
  if (kind == ValueKind::kError && a > 0 && t > 0) {
    return InvalidArgumentError(both +
                                "rises with the rate, as a quality does (PSNR: higher is better), but --error "
                                "reads the value column as an error (lower is better): drop --error");
  }
  return Status::Ok();
}

Status RunBdrate(const BdrateArgs& args) {
  const ValueKind kind = args.error ? ValueKind::kError : ValueKind::kQuality;
  // Methods in the order asked, without repeats; "all" expands in place.
  std::vector<BdMethod> methods;
  std::set<BdMethod> seen;
  auto add = [&](BdMethod m) {
    if (seen.insert(m).second) methods.push_back(m);
  };
  for (const std::string& name : args.methods) {
    if (name == "all") {
      for (BdMethod m : {BdMethod::kPchip, BdMethod::kCubic, BdMethod::kAkima}) add(m);
    } else {
      ASSIGN_OR_RETURN(const BdMethod m, ParseBdMethod(name));
      add(m);
    }
  }
  if (methods.empty()) add(BdMethod::kPchip);  // DESIGN.md §8 default

  // The CSV paths name the curves, so every refusal points at a file.
  BdOptions options;
  options.anchor_name = args.anchor;
  options.test_name = args.test;
  options.warn_overlap_below = args.min_overlap;
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(const std::vector<RdPoint> anchor, ReadRdCsv(args.anchor, kind));
  ASSIGN_OR_RETURN(const std::vector<RdPoint> test, ReadRdCsv(args.test, kind));
  RETURN_IF_ERROR(CheckValueKind(args, anchor, test, kind));

  // Compute everything first so a failed command prints nothing at all. One
  // method asked: its refusal is the command's. Several: a method the curves
  // do not allow (cubic with 3 points) is n/a with the reason and the others
  // print; the command fails only when none can be computed, or on a bug.
  std::vector<BdResult> results(methods.size());
  std::vector<std::string> not_computed(methods.size());  // the reason, "" when computed
  Status first_refusal;
  size_t computed = 0;
  for (size_t i = 0; i < methods.size(); ++i) {
    StatusOr<BdResult> r = ComputeBdRate(anchor, test, kind, methods[i], options);
    if (r.ok()) {
      results[i] = std::move(*r);
      ++computed;
      continue;
    }
    if (methods.size() == 1 || r.status().code() != StatusCode::kInvalidArgument) return r.status();
    if (first_refusal.ok()) first_refusal = r.status();
    not_computed[i] = r.status().message();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    results[i].bd_rate_percent = results[i].bd_quality = nan;
    results[i].overlap_fraction = results[i].rate_overlap_fraction = nan;
  }
  if (computed == 0) return first_refusal;

  const std::string quality_unit = kind == ValueKind::kError ? "dB of -10*log10(error)" : "units of the value column";
  std::set<std::string> printed;
  for (size_t i = 0; i < methods.size(); ++i) {
    for (const std::string& w : results[i].warnings) {
      // The overlap warnings are the same for every method: print each once.
      if (printed.insert(w).second) std::cerr << "famcbench: warning: " << w << "\n";
    }
  }

  // JSON is for scripts (CI gates): full precision numbers, fixed keys.
  if (args.json) {
    nlohmann::json out;
    out["anchor"] = args.anchor;
    out["test"] = args.test;
    out["anchor_points"] = anchor.size();
    out["test_points"] = test.size();
    out["value_kind"] = ValueKindName(kind);
    out["quality_axis"] = kind == ValueKind::kError ? "-10*log10(error)" : "value";
    out["bd_quality_unit"] = quality_unit;
    nlohmann::json list = nlohmann::json::array();
    for (size_t i = 0; i < methods.size(); ++i) {
      const BdResult& r = results[i];
      nlohmann::json j;
      j["method"] = BdMethodName(methods[i]);
      j["bd_rate_percent"] = r.bd_rate_percent;
      j["bd_quality"] = r.bd_quality;  // NaN is written as null
      j["overlap_fraction"] = r.overlap_fraction;
      j["rate_overlap_fraction"] = r.rate_overlap_fraction;
      j["warnings"] = r.warnings;
      if (!not_computed[i].empty()) j["not_computed"] = not_computed[i];  // the figures above are null
      list.push_back(std::move(j));
    }
    out["results"] = std::move(list);
    std::cout << JsonText(out, 2) << "\n";
    return Status::Ok();
  }

  // The table rounds to 4 decimals, the precision the goldens are quoted at.
  std::cout << "anchor: " << args.anchor << " (" << anchor.size() << " points)\n"
            << "test:   " << args.test << " (" << test.size() << " points)\n"
            << "value:  " << ValueKindName(kind)
            << (kind == ValueKind::kError ? " (lower is better; Q = -10*log10(error))\n"
                                          : " (higher is better; Q = value)\n")
            << "BD-quality in " << quality_unit << "\n\n";
  std::printf("%-7s %12s %12s %10s %13s\n", "method", "BD-rate[%]", "BD-quality", "Q-overlap", "rate-overlap");
  std::fflush(stdout);
  for (size_t i = 0; i < methods.size(); ++i) {
    const BdResult& r = results[i];
    std::printf("%-7s %12s %12s %10s %13s\n", BdMethodName(methods[i]), Fixed(r.bd_rate_percent, "%+.4f").c_str(),
                Fixed(r.bd_quality, "%+.4f").c_str(), Fixed(100 * r.overlap_fraction, "%.1f%%").c_str(),
                Fixed(100 * r.rate_overlap_fraction, "%.1f%%").c_str());
  }
  for (size_t i = 0; i < methods.size(); ++i) {
    if (!not_computed[i].empty()) std::printf("%s: n/a: %s\n", BdMethodName(methods[i]), not_computed[i].c_str());
  }
  std::printf(
      "\nBD-rate < 0: the test needs fewer bits for the same quality; "
      "BD-quality > 0: the test is better at the same rate.\n");
  std::fflush(stdout);
  return Status::Ok();
}

}  // namespace

CommandRunner AddBdrateCommand(CLI::App& app) {
  auto args = std::make_shared<BdrateArgs>();
  CLI::App* cmd =
      app.add_subcommand("bdrate",
                         "Bjontegaard delta rate (BD-rate, %) and delta quality of TEST against ANCHOR (DESIGN.md "
                         "section 8). Each CSV has a header line, then one 'rate,value' point a line (any order, "
                         "blank lines ignored); both files must use the same rate unit (kbps, bpvf, bytes).");
  cmd->add_option("anchor", args->anchor, "CSV of the anchor (reference) curve")->required()->type_name("ANCHOR.csv");
  cmd->add_option("test", args->test, "CSV of the tested curve")->required()->type_name("TEST.csv");
  // --quality is the default; it exists so scripts can say so explicitly.
  CLI::Option* quality = cmd->add_flag(
      "--quality", args->quality, "the value column is a quality, higher is better (PSNR in dB, ...); the default");
  CLI::Option* error =
      cmd->add_flag("--error", args->error,
                    "the value column is an error, lower is better and > 0 (KG, RMSE, Da); it is mapped to "
                    "Q = -10*log10(error), and BD-quality is then in dB of that Q (+1 = 0.794x the error)");
  error->excludes(quality);
  cmd->add_option("--method", args->methods,
                  "curve fit: pchip (piecewise cubic Hermite, JCT-VC/JVET, the default; >= 2 "
                  "points), cubic (least-squares cubic polynomial, VCEG-M33; >= 4 points), akima "
                  "(>= 2 points) or all; repeat the option or give a comma list for several. With several, "
                  "a method the curves do not allow (cubic with 3 points) is printed n/a with the reason and the "
                  "command still succeeds if another one is computed")
      ->expected(1)
      ->allow_extra_args(false)  // one NAME per --method, so positionals may follow
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',')
      ->check(CLI::IsMember({"pchip", "cubic", "akima", "all"}))
      ->type_name("NAME");
  cmd->add_option("--min-overlap", args->min_overlap,
                  "warn when the curves' ranges overlap by less than this fraction (0..1) of "
                  "their union, on the quality axis (BD-rate) or the log-rate axis (BD-quality)")
      ->capture_default_str()
      ->type_name("FRACTION");
  cmd->add_flag("--json", args->json,
                "print one JSON object (bd_rate_percent, bd_quality, overlap fractions and "
                "warnings per method; a method not computed has null figures and its reason in not_computed) "
                "instead of the table; warnings also go to stderr");
  // The arguments live in a shared_ptr: CLI11 binds to them at setup and the
  // runner reads them after parsing.
  return [args] {
    const Status s = RunBdrate(*args);
    return s.ok() ? 0 : ReportError(s);
  };
}

}  // namespace famc::cli
