// The `bench:` section of a bench config. Keys and defaults:
//
//   bench:
//     methods: [pathtrace, ellipsoidal]  # estimators to ladder, in this order
//     ladder:                            # render.samples per rung, strictly increasing
//       pathtrace: [64, 128, ..., 4096]  #   default: doubling 64 .. 4096 (7 rungs)
//       ellipsoidal: [1, 2, ..., 64]     #   default: doubling 1 .. 64 (7 rungs)
//     time_ladder:                       # optional extra rungs by render.time_budget (s)
//       pathtrace: [0.5, 1, 2]           #   (fitted passes: render/pass_schedule.h)
//     reference:
//       method: ellipsoidal              # the lower-variance estimator (default ellipsoidal)
//       samples: 0                       # total over its two halves; 0 = 8 x its top rung
//     repeats: 1                         # independent seeds per rung (1..100)
//     cache_dir: ""                      # reference cache; "" = default_reference_cache_dir()
//
// The rest of the file is parsed as a render config, to which `bench` is one more valid key.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "ellipsis/bench/speed_bench.h"
#include "ellipsis/render/estimator.h"

namespace ellipsis {

namespace {

// `name` when an estimator registered it (render/estimator.h), a located error otherwise.
std::string method_from(const ConfigNode& n, const std::string& name) {
  const std::vector<std::string> names = estimator_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return name;
  n.fail(fmt::format("'{}' is not one of: {}", name, fmt::join(names, ", ")));
}

// The baseline first, then every other registered estimator.
std::vector<std::string> default_methods() {
  std::vector<std::string> out{kBaselineMethod};
  for (const std::string& name : estimator_names())
    if (name != kBaselineMethod) out.push_back(name);
  return out;
}

std::vector<long long> default_ladder(const std::string& m) {
  std::vector<long long> out;
  const long long lo = m == kBaselineMethod ? 64 : 1;
  for (long long s = lo; s <= lo * 64; s *= 2) out.push_back(s);
  return out;
}

template <typename T>
void check_increasing(const ConfigNode& n, const std::vector<T>& v) {
  if (v.empty()) n.fail("expected a non-empty list");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0)) n.fail(fmt::format("budget {} must be > 0", v[i]));
    if (i > 0 && !(v[i] > v[i - 1])) n.fail("budgets must be strictly increasing (coarse to fine)");
  }
}

// A map keyed by method names that must all be among `methods`.
void check_method_map(const ConfigNode& n, const std::vector<std::string>& methods) {
  for (const std::string& key : estimator_names()) {
    if (!n.has(key)) continue;
    const std::string m = method_from(n, key);
    if (std::find(methods.begin(), methods.end(), m) == methods.end())
      n.child(key).fail(fmt::format("'{}' is not in bench.methods", key));
  }
  n.reject_unread_keys();
}

}  // namespace

const char* to_string(BudgetKind kind) {
  return kind == BudgetKind::Samples ? "samples" : "seconds";
}

BenchSettings parse_bench_settings(const ConfigNode& bench) {
  BenchSettings s;

  std::vector<std::string> methods = default_methods();
  const ConfigNode mn = bench.child("methods");
  if (mn.defined()) {
    if (!mn.is_sequence() || mn.size() == 0) mn.fail("expected a non-empty list of methods");
    methods.clear();
    for (std::size_t i = 0; i < mn.size(); ++i) {
      const ConfigNode e = mn.element(i);
      const std::string m = method_from(e, e.as_string());
      if (std::find(methods.begin(), methods.end(), m) != methods.end()) e.fail("listed twice");
      methods.push_back(m);
    }
  }

  const ConfigNode ladder = bench.child("ladder"), tl = bench.child("time_ladder");
  check_method_map(ladder, methods);
  check_method_map(tl, methods);
  for (const std::string& m : methods) {
    BenchLadder l;
    l.method = m;
    const std::string& key = m;
    const ConfigNode ln = ladder.child(key);
    if (ln.defined()) {
      l.samples = ln.as_ints();
      check_increasing(ln, l.samples);
    } else if (!tl.has(key)) {
      l.samples = default_ladder(m);
    }
    const ConfigNode tn = tl.child(key);
    if (tn.defined()) {
      l.time_budgets = tn.as_doubles();
      check_increasing(tn, l.time_budgets);
      for (double t : l.time_budgets)
        if (t > 1e5) tn.fail("time budgets must be <= 1e5 s");
    }
    s.ladders.push_back(std::move(l));
  }

  const ConfigNode ref = bench.child("reference");
  s.reference_method = method_from(
      ref.child("method"), ref.get_choice("method", "ellipsoidal", {"ellipsoidal", "pathtrace"}));
  s.reference_samples = ref.get_int("samples", 0, 0, 1LL << 40);
  if (s.reference_samples == 1)
    ref.child("samples").fail("the reference needs >= 2 samples (two halves)");
  if (s.reference_samples == 0) {
    long long top = default_ladder(s.reference_method).back();
    for (const auto& l : s.ladders)
      if (l.method == s.reference_method && !l.samples.empty()) top = l.samples.back();
    s.reference_samples = 8 * top;
  }
  ref.reject_unread_keys();
  s.repeats = int(bench.get_int("repeats", 1, 1, 100));
  s.cache_dir = bench.get_path("cache_dir", {});
  bench.reject_unread_keys();
  return s;
}

BenchConfig load_bench_config(const std::filesystem::path& path,
                              const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::load_file(path, overrides);
  const ConfigNode root = ConfigNode::root(doc);
  // The bench section is parsed first: asking for it makes `bench` a valid top-level key of the
  // render config that follows (config_node.h), so the rest parses as an ordinary render config.
  BenchConfig c;
  c.bench = parse_bench_settings(root.child("bench"));
  c.render = parse_render_config(root);
  c.name = path.stem().string();
  return c;
}

}  // namespace ellipsis
