#include "knudsen/compare/combine.hpp"

#include <cmath>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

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

}  // namespace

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
  out.comments = first.comments;
  out.comments.push_back(
      fmt::format("knudsen combine: mean of {} independent runs ({}); *_se the "
                  "standard error of the mean",
                  runs.size(), sources));
  for (std::size_t c = 0; c < first.columns(); ++c) {
    const std::string& name = first.names()[c];
    std::vector<double> values(first.rows(), 0.0);
    if (ends_with(name, "_se")) {  // √(Σ σ²)/n
      for (const auto& run : runs)
        for (std::size_t i = 0; i < values.size(); ++i) values[i] += std::pow(run.column(c)[i], 2);
      for (double& v : values) v = std::sqrt(v) / n;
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
