#include "knudsen/compare/combine.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"
#include "knudsen/md/output.hpp"

namespace knudsen::compare {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The comment line of a knudsen md profile without its seed: two runs of the same system differ
// only there.
std::string system_line(const Table& t, std::string* seed) {
  static const std::regex seed_pattern(R"(, seed = (\S+))");
  for (const auto& c : t.comments) {
    if (c.rfind("knudsen md", 0) != 0) continue;
    std::smatch match;
    if (seed && std::regex_search(c, match, seed_pattern)) *seed = match[1].str();
    // the scene's file name differs from run to run: compare from the ':' on
    const auto colon = c.find(':');
    return std::regex_replace(colon == std::string::npos ? c : c.substr(colon), seed_pattern, "");
  }
  return {};
}

// A run's "independent strips of R (...): nu = 19.7, T = 9.21, ..." line (md/output.hpp), if it
// has one: R and the value per quantity.
struct IndependentStrips {
  double of = 0;
  std::map<std::string, double> count;
};

bool is_independent_strips_line(const std::string& line) {
  return line.rfind(md::independent_strips_prefix, 0) == 0;
}

std::optional<IndependentStrips> independent_strips(const Table& t) {
  static const std::regex pattern(R"(^independent strips of (\d+) .*\): (.*)$)");
  static const std::regex entry(R"((\w+) = ([-+0-9.eE]+))");
  for (const auto& c : t.comments) {
    std::smatch match;
    if (!is_independent_strips_line(c) || !std::regex_match(c, match, pattern)) continue;
    IndependentStrips out;
    out.of = std::stod(match[1].str());
    const std::string entries = match[2].str();
    for (std::sregex_iterator it(entries.begin(), entries.end(), entry), end; it != end; ++it)
      out.count[(*it)[1].str()] = std::stod((*it)[2].str());
    return out;
  }
  return std::nullopt;
}

// The runs' mean of what `name`'s strips are worth together, as a fraction of the strips; none
// unless every run says.
std::optional<double> independent_fraction(const std::vector<Table>& runs,
                                           const std::string& name) {
  double sum = 0;
  for (const auto& run : runs) {
    const auto strips = independent_strips(run);
    if (!strips || !strips->count.count(name) || !(strips->of > 0)) return std::nullopt;
    sum += std::clamp(strips->count.at(name) / strips->of, 0.0, 1.0);
  }
  return sum / double(runs.size());
}

// The combined profile's line: each quantity's mean over the runs (they describe one system).
std::string combined_independent_strips_line(const std::vector<Table>& runs) {
  const auto first = independent_strips(runs.front());
  if (!first) return {};
  std::vector<std::string> parts;
  for (const auto& [name, value] : first->count) {
    double sum = 0;
    for (const auto& run : runs) {
      const auto strips = independent_strips(run);
      if (!strips || !strips->count.count(name)) return {};
      sum += strips->count.at(name);
    }
    parts.push_back(fmt::format("{} = {:.3g}", name, sum / double(runs.size())));
  }
  return fmt::format("{} {:.0f} (the mean of the runs'; the strips' errors are correlated): {}",
                     md::independent_strips_prefix, first->of, fmt::join(parts, ", "));
}

// The check of one quantity recorded in the output's comments (and, when it scales, in the
// warnings); returns the factor for its _se: R when significant, else 1.
double scatter_factor(const std::vector<Table>& runs, const std::string& name,
                      std::vector<std::string>& comments, std::vector<std::string>& warnings) {
  const ScatterCheck check = check_scatter(runs, name);
  // a zero error where the runs differ contradicts their scatter, and no factor can mend it
  for (const std::size_t i : check.left_out) {
    const auto differs = [&](const Table& run) {
      return run.column(name)[i] != runs.front().column(name)[i];
    };
    if (std::any_of(runs.begin(), runs.end(), differs)) {
      warnings.push_back(fmt::format(
          "{}: {}_se is zero in some run at x = {} although the runs differ there: the combined "
          "{}_se understates the error there",
          name, name, runs.front().column("x")[i], name));
      break;
    }
  }
  const std::string left_out =
      check.left_out.empty() ? ""
                             : fmt::format(" ({} of {} strips left out: a zero {}_se in some run)",
                                           check.left_out.size(), runs.front().rows(), name);
  if (check.dof == 0) {
    comments.push_back(fmt::format(
        "knudsen combine: {}: scatter not checked: every strip has a zero {}_se in some run", name,
        name));
    return 1.0;
  }
  const double R = check.birge_ratio();
  const std::string dof =
      std::abs(check.effective_dof - double(check.dof)) > 0.5
          ? fmt::format("dof = {}, effective dof = {:.3g}", check.dof, check.effective_dof)
          : fmt::format("dof = {}", check.dof);
  const std::string stats = fmt::format(
      "R = {:.3f} +- {:.3f} (chi2 = {:.4g}, {}; significant below R = {:.3f} and above R "
      "= {:.3f}){}",
      R, check.birge_ratio_uncertainty(), check.chi2, dof, check.significant_low_ratio(),
      check.significant_ratio(), left_out);
  if (!check.significant() && !check.significantly_low()) {
    comments.push_back(fmt::format("knudsen combine: {}: {}: {}_se not scaled", name, stats, name));
    return 1.0;
  }
  comments.push_back(
      fmt::format("knudsen combine: {}: {}: {}_se multiplied by {:.3f}", name, stats, name, R));
  warnings.push_back(fmt::format(
      "{}: the runs scatter {:.2f} times {} than their standard errors say (chi2 = {:.4g} for "
      "{:.3g} degrees of freedom, beyond 2 sigma: the errors are too {}): {}_se multiplied by "
      "{:.3f}",
      name, check.significant() ? R : 1 / R, check.significant() ? "more" : "less", check.chi2,
      check.effective_dof, check.significant() ? "small" : "large", name, R));
  return R;
}

std::string base_name(const std::string& se_name) {
  return se_name.substr(0, se_name.size() - 3);
}

}  // namespace

// Why a ratio of sums. Let run r's value in strip i scatter about the truth with variance
// k²σ_ri² (k = 1 when the stated σ are right). About the plain mean x̄_i of the n runs,
// E[Σ_r (x_ri − x̄_i)²] = k²(n − 1) mean_r σ_ri² exactly, for any unequal σ_ri (runs of one system
// but of different lengths). So
//
//     R² = Σ_i Σ_r (x_ri − x̄_i)² / ((n − 1) Σ_i mean_r σ_ri²)
//
// estimates k² (the scale of the errors' variance, pooled over strips as the seed test of
// docs/accuracy-vs-time.md pools it), and R scales the plain mean's standard error √(Σ_r σ²)/n to
// its true k√(Σ_r σ²)/n. Recorded as chi2 = dof·R², dof = strips × (n − 1). Why not
// Σ (x − x̃)²/σ_ri² about the weighted mean, each deviation over its own run's σ: every σ̂ is
// itself an estimate, and E[1/σ̂²] > 1/σ² — for q on runs of 2,000 collisions per particle its
// σ̂ scatters by 37–64% from run to run, and E[1/σ̂²]·E[σ̂²] = 3.0–4.9 (Figs. 2, 5, 7, 8c;
// bench/calibrate_errors.py, docs/accuracy-vs-time.md §3a), so that χ² reads right errors as two
// to three times too small. The ratio of sums averages the σ̂² before dividing: pairs of seeds
// (bench/scatter_check_pairs.py) give mean R² = 1.1–2.2 for q at that length (its errors are in
// fact 10–30% small there) and 0.9–1.1 for ν, T and q_coll.
ScatterCheck check_scatter(const std::vector<Table>& runs, const std::string& name) {
  ScatterCheck check;
  if (runs.empty()) return check;
  const std::size_t rows = runs.front().rows();
  const double n = double(runs.size());
  // Σ_i Σ_r (x_ri − x̄_i)², and per strip its expected value t1 = (1 − 1/n) Σ_r σ_r² and half its
  // variance t2 = tr((AΣ)²) = (1 − 1/n)² Σ_r σ_r⁴ + ((Σ_r σ_r²)² − Σ_r σ_r⁴)/n² (A = I − J/n,
  // Σ = diag σ_r²): R² = Σ Q / Σ t1 has the spread of (Σ t1)²/Σ t2 independent χ² terms
  // (Satterthwaite; = dof when every σ is equal, fewer when they differ)
  double deviations = 0, t1 = 0, t2 = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const auto usable = [&](const Table& run) { return run.column(name + "_se")[i] > 0; };
    if (!std::all_of(runs.begin(), runs.end(), usable)) {
      check.left_out.push_back(i);
      continue;
    }
    double mean = 0, sum2 = 0, sum4 = 0;
    for (const auto& run : runs) {
      const double se2 = std::pow(run.column(name + "_se")[i], 2);
      mean += run.column(name)[i] / n;
      sum2 += se2;
      sum4 += se2 * se2;
    }
    for (const auto& run : runs) deviations += std::pow(run.column(name)[i] - mean, 2);
    t1 += (1 - 1 / n) * sum2;
    t2 += std::pow(1 - 1 / n, 2) * sum4 + (sum2 * sum2 - sum4) / (n * n);
    check.dof += runs.size() - 1;
  }
  if (check.dof == 0) return check;
  check.chi2 = deviations / t1 * double(check.dof);
  double effective = t1 * t1 / t2;
  if (const auto fraction = independent_fraction(runs, name)) {
    effective *= *fraction;
    check.strips_correlated = true;
  }
  check.effective_dof = std::max(1.0, effective);
  return check;
}

double ScatterCheck::birge_ratio() const {
  return dof > 0 ? std::sqrt(chi2 / double(dof)) : 0.0;
}

// R² has mean 1 and standard deviation √(2/dof_eff) when the errors are right; beyond two of
// these it is exceeded by chance with probability 5.0% at dof_eff = 1, 3.5% at 28, 3.0% at 84 and
// 2.3% as dof_eff → ∞ (scipy.stats.chi2.sf(dof + 2√(2 dof), dof), R² taken as χ²/dof with dof_eff
// degrees of freedom). dof_eff counts the correlation of a run's strips where the runs give it
// (knudsen md's "independent strips" line): a q profile of two seeds, its strips worth ~1.5
// independent ones, is then not rescaled on the chance value of one χ²₁: pairs of seeds of Figs.
// 2, 5, 7, 8c at 2,000 and 8,000 collisions per particle (bench/scatter_check_pairs.py) rescale q
// in 0–19% of pairs counting it, in 47–88% taking the strips as independent.
double ScatterCheck::significant_ratio() const {
  return dof > 0 ? std::sqrt(1 + 2 * std::sqrt(2 / effective_dof)) : 0.0;
}

// The mirror image: R² below 1 − 2√(2/dof_eff) happens by chance with probability 0.4% at
// dof_eff = 28, 1.2% at 84 and 2.3% as dof_eff → ∞ (scipy.stats.chi2.cdf(dof − 2√(2 dof), dof));
// for dof_eff < 8 the limit is below 0 and never reached.
double ScatterCheck::significant_low_ratio() const {
  if (dof == 0) return 0.0;
  const double limit = 1 - 2 * std::sqrt(2 / effective_dof);
  return limit > 0 ? std::sqrt(limit) : 0.0;
}

double ScatterCheck::birge_ratio_uncertainty() const {
  return dof > 0 ? birge_ratio() / std::sqrt(2.0 * effective_dof) : 0.0;
}

Table combine_runs(const std::vector<Table>& runs, std::vector<std::string>& warnings) {
  if (runs.size() < 2) throw InputError("combine: at least two runs are needed");
  const Table& first = runs.front();
  if (!first.has("x")) throw InputError(fmt::format("{}: missing column 'x'", first.source()));
  std::set<std::string> seeds;
  std::string first_seed;
  const std::string system = system_line(first, &first_seed);
  if (!first_seed.empty()) seeds.insert(first_seed);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const Table& run = runs[r];
    if (run.names() != first.names()) {
      throw InputError(
          fmt::format("{}: its columns differ from those of {}", run.source(), first.source()));
    }
    if (run.rows() != first.rows()) {
      throw InputError(fmt::format("{}: {} rows, but {} has {}", run.source(), run.rows(),
                                   first.source(), first.rows()));
    }
    for (std::size_t i = 0; i < run.rows(); ++i) {
      const double a = first.column("x")[i], b = run.column("x")[i];
      if (std::abs(a - b) > 1e-12 * std::max(1.0, std::abs(a))) {
        throw InputError(
            fmt::format("{}: x = {} where {} has x = {}", run.where(i, "x"), b, first.source(), a));
      }
    }
    std::string seed;
    if (system_line(run, &seed) != system) {
      warnings.push_back(
          fmt::format("{} describes another system than {}", run.source(), first.source()));
    }
    if (!seed.empty() && !seeds.insert(seed).second) {
      warnings.push_back(
          fmt::format("{} has the seed {} of another run: the runs are not "
                      "independent, and the combined standard errors are too small",
                      run.source(), seed));
    }
  }
  const double n = double(runs.size());
  Table out(std::vector<std::string>{}, "combined");
  std::string sources;
  for (const auto& run : runs) sources += (sources.empty() ? "" : ", ") + run.source();
  for (const auto& c : first.comments)
    if (!is_independent_strips_line(c)) out.comments.push_back(c);
  if (const std::string line = combined_independent_strips_line(runs); !line.empty())
    out.comments.push_back(line);
  out.comments.push_back(
      fmt::format("knudsen combine: mean of {} independent runs ({}); *_se the "
                  "standard error of the mean, scaled to the runs' scatter where it differs "
                  "significantly from their errors",
                  runs.size(), sources));
  out.comments.push_back(
      "knudsen combine: scatter check: R^2 = sum over strips and runs of (x - mean)^2 / "
      "((runs - 1) x sum over strips of the runs' mean se^2), chi2 = dof R^2, dof = strips x "
      "(runs - 1); NAME_se is multiplied by R when "
      "|chi2/dof - 1| > 2 sqrt(2/dof_eff) (2 sigma): up when the errors are too small, down when "
      "too large; dof_eff: the degrees of freedom of R^2's spread, fewer than dof where the "
      "runs' errors differ and, where the runs say what their correlated strips are worth "
      "together (independent strips), times (independent strips)/strips");
  for (std::size_t c = 0; c < first.columns(); ++c) {
    const std::string& name = first.names()[c];
    std::vector<double> values(first.rows(), 0.0);
    if (ends_with(name, "_se")) {  // √(Σ σ²)/n
      for (const auto& run : runs)
        for (std::size_t i = 0; i < values.size(); ++i) values[i] += std::pow(run.column(c)[i], 2);
      for (double& v : values) v = std::sqrt(v) / n;
      if (first.has(base_name(name))) {
        const double factor = scatter_factor(runs, base_name(name), out.comments, warnings);
        for (double& v : values) v *= factor;
      }
    } else if (name == "x") {
      values = first.column(c);
    } else {
      for (const auto& run : runs)
        for (std::size_t i = 0; i < values.size(); ++i) values[i] += run.column(c)[i];
      for (double& v : values) v /= n;
    }
    out.add_column(name, std::move(values));
  }
  return out;
}

}  // namespace knudsen::compare
