#include "tiers_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace uwb::real_data {
namespace {

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

double standard_error(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double s2 = 0.0;
  for (double x : v) s2 += (x - m) * (x - m);
  return std::sqrt(s2 / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

double p95(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.95 * static_cast<double>(v.size() - 1) + 0.5)];
}

// The errors of `score` for the updates of `tags`, each with its rank among its tag's updates.
struct Ranked {
  std::vector<double> all, first, rest;
  int updates = 0;
};

Ranked ranked(const Run& run, const Score& score, const std::vector<std::uint16_t>& tags) {
  Ranked r;
  std::map<std::uint16_t, int> seen;
  for (const auto& [index, error] : score.errors) {
    const std::uint16_t tag = run.updates[index].tag;
    if (std::find(tags.begin(), tags.end(), tag) == tags.end()) continue;
    const int rank = seen[tag]++;
    ++r.updates;
    if (std::isnan(error)) continue;
    r.all.push_back(error);
    (rank < kFirstUpdates ? r.first : r.rest).push_back(error);
  }
  return r;
}

Figures figures(const Run& run, const Score& score, const std::vector<std::uint16_t>& tags) {
  const Ranked r = ranked(run, score, tags);
  Figures f;
  f.updates = r.updates;
  f.fixed = static_cast<int>(r.all.size());
  f.mean_m = mean(r.all);
  f.p95_m = p95(r.all);
  f.first_mean_m = mean(r.first);
  f.first_worst_m = r.first.empty() ? NAN : *std::max_element(r.first.begin(), r.first.end());
  f.first_se_m = standard_error(r.first);
  f.rest_mean_m = mean(r.rest);
  f.rest_p95_m = p95(r.rest);
  return f;
}

Worse worse(const Run& run, const Score& product, const Score& simple, const std::vector<std::uint16_t>& tags) {
  std::map<std::size_t, double> reference(simple.errors.begin(), simple.errors.end());
  Worse w;
  for (const auto& [index, error] : product.errors) {
    const auto it = reference.find(index);
    if (it == reference.end() || std::isnan(it->second)) continue;
    if (std::find(tags.begin(), tags.end(), run.updates[index].tag) == tags.end()) continue;
    ++w.compared;
    if (std::isnan(error)) {
      ++w.updates;
      continue;
    }
    const double excess = error - it->second;
    if (excess <= 0.0) continue;
    w.mean_excess_m += excess;
    w.max_excess_m = std::max(w.max_excess_m, excess);
    ++w.updates;
  }
  if (w.updates > 0) w.mean_excess_m /= w.updates;
  return w;
}

void print_line(const std::string& label, const Figures& f) {
  std::printf("[tiers] %-28s mean %.3f m, p95 %.3f m, fixed %d/%d; first %d updates mean %.3f (se %.3f) worst %.3f m, "
              "the rest mean %.3f p95 %.3f m\n",
              label.c_str(), f.mean_m, f.p95_m, f.fixed, f.updates, kFirstUpdates, f.first_mean_m,
              f.first_se_m, f.first_worst_m, f.rest_mean_m, f.rest_p95_m);
}

void print_worse(const std::string& label, const Worse& w) {
  std::printf("[tiers] %-28s worse than the simple fit in %d of %d updates, by %.3f m on average, at most %.3f m\n",
              label.c_str(), w.updates, w.compared, w.mean_excess_m, w.max_excess_m);
}

}  // namespace

Comparison compare(const Run& run, const Score& product, const Score& simple, const std::vector<std::uint16_t>& tags) {
  Comparison c;
  for (std::uint16_t tag : tags) {
    const std::vector<std::uint16_t> one{tag};
    c.tags.push_back({tag, figures(run, product, one), figures(run, simple, one), worse(run, product, simple, one)});
  }
  c.product = figures(run, product, tags);
  c.simple = figures(run, simple, tags);
  c.worse = worse(run, product, simple, tags);
  return c;
}

void print(const Comparison& c, const std::string& name) {
  for (const TagFigures& t : c.tags) {
    const std::string tag = "tag " + std::to_string(t.tag);
    print_line(tag + " " + name, t.product);
    print_line(tag + " simple fit", t.simple);
    print_worse(tag + " " + name, t.worse);
  }
  print_line("all tags " + name, c.product);
  print_line("all tags simple fit", c.simple);
  print_worse("all tags " + name, c.worse);
  std::printf("[tiers] %s / simple fit: %.3f (goal <= 0.8)\n", name.c_str(), c.product.mean_m / c.simple.mean_m);
}

}  // namespace uwb::real_data
