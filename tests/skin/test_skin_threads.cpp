// SPDX-License-Identifier: MIT
// The threading contract of skin.hpp's opening comment: the queries of one Skin run from
// several threads at once give, bit for bit, the answers of one thread alone, whatever the
// other threads ask and whatever the same thread asked before (the per-thread caches of
// half-spaces and frames are keyed by the Skin, never handed out); spans returned into the
// Skin stay valid; stats() counts every thread's calls.
#include <gtest/gtest.h>

#include <barrier>
#include <bit>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "skinmesh/skin/skin.hpp"
#include "support/skin_inputs.hpp"
#include "support/test_random.hpp"

namespace skinmesh {
namespace {

using skin::Crossing;
using skin::MixedCell;
using skin::Skin;
using test::random_unit;

struct Query {
  Point3 x;
  Vec3 d;
};

std::vector<WeightedPoint> random_spheres(test::Rng& rng, int n, double box) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < n; ++i)
    s.push_back(
        WeightedPoint::from_radius(test::uniform_point(rng, 0, box), rng.uniform(0.3, 1.2)));
  return s;
}

// Every answer of the queries at x (direction d) as bit patterns, so that equal means
// identical, NaN included.
class Answers {
 public:
  void add(double v) { bits_.push_back(std::bit_cast<std::uint64_t>(v)); }
  void add(std::uint64_t v) { bits_.push_back(v); }
  void add(const Point3& p) { add(p.x), add(p.y), add(p.z); }
  void add(const Vec3& v) { add(v.x), add(v.y), add(v.z); }
  void add(MixedCell c) { add(std::uint64_t{c.dim} << 32 | c.index); }
  void add(const Crossing& c) {
    add(c.t), add(c.point), add(c.cell), add(std::uint64_t{c.entering});
  }
  void add(const std::vector<Crossing>& xs) {
    add(std::uint64_t{xs.size()});
    for (const Crossing& c : xs) add(c);
  }
  const std::vector<std::uint64_t>& bits() const { return bits_; }

 private:
  std::vector<std::uint64_t> bits_;
};

std::vector<std::uint64_t> answers(const Skin& sk, const Query& q, bool closest) {
  Answers a;
  const MixedCell c = sk.locate(q.x);
  a.add(c);
  a.add(sk.value(q.x));
  a.add(sk.gradient(q.x));
  a.add(sk.normal(q.x));
  a.add(sk.local_length_scale(q.x));
  a.add(std::uint64_t{sk.nearest_sphere(q.x)});
  a.add(std::uint64_t{sk.body_component(q.x)});
  if (c.valid()) {
    a.add(sk.locate(q.x + 0.3 * q.d, c));
    a.add(sk.margin(c, q.x));
    std::vector<skin::CellPlane> planes;
    sk.planes(c, planes);
    for (const skin::CellPlane& p : planes) a.add(p.n), a.add(p.c), a.add(p.across);
    a.add(sk.value_in(c, q.x));
    a.add(sk.delta_part(c, q.d));
  }
  a.add(sk.intersect_segment(q.x, q.x + 2.0 * q.d));
  std::vector<Crossing> reused;
  sk.intersect_segment(q.x - q.d, q.x + q.d, c, reused);
  a.add(reused);
  a.add(sk.intersect_ray(q.x, q.d, 3));
  const auto p = sk.project(q.x, q.d);
  a.add(std::uint64_t{p.has_value()});
  if (p) a.add(*p);
  if (closest) {
    const auto cp = sk.closest_point(q.x);
    a.add(std::uint64_t{cp.has_value()});
    if (cp) a.add(*cp);
  }
  return a.bits();
}

TEST(SkinThreads, ConcurrentQueriesGiveTheSingleThreadedAnswers) {
  test::Rng rng;
  // Two skins, queried alternately on each thread: the cache slots of one must never answer
  // for the other (same cell indices, different complexes).
  const Skin a(random_spheres(rng, 150, 6.0), {0.5});
  const Skin b(random_spheres(rng, 60, 4.0), {0.3});
  const Skin* skins[2] = {&a, &b};
  constexpr std::size_t kQueries = 600;
  std::vector<Query> queries;
  for (std::size_t i = 0; i < kQueries; ++i)
    queries.push_back({test::uniform_point(rng, -1, 7), random_unit(rng)});
  auto closest = [](std::size_t i) { return i % 10 == 0; };

  std::vector<std::vector<std::uint64_t>> expected[2];
  const auto before = a.stats();
  for (int k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < kQueries; ++i)
      expected[k].push_back(answers(*skins[k], queries[i], closest(i)));
  const std::size_t calls_per_pass = a.stats().locate_calls - before.locate_calls;
  ASSERT_GT(calls_per_pass, kQueries);

  // A span into the Skin, taken before the threads run.
  const MixedCell some = a.locate(queries[0].x);
  ASSERT_TRUE(some.valid());
  const auto ids = a.cell_spheres(some);
  const std::vector<std::uint32_t> ids_copy(ids.begin(), ids.end());

  // Each thread starts at its own offset and alternates the skins, so the threads' caches
  // have different histories; the barrier starts them together.
  constexpr unsigned kThreads = 4;
  std::barrier start(kThreads);
  std::vector<std::vector<std::string>> failures(kThreads);
  const auto mid = a.stats();
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      start.arrive_and_wait();
      for (std::size_t n = 0; n < 2 * kQueries; ++n) {
        const std::size_t i = (n / 2 + t * kQueries / kThreads) % kQueries;
        const int k = static_cast<int>((n + t) % 2);
        if (answers(*skins[k], queries[i], closest(i)) != expected[k][i])
          failures[t].push_back("skin " + std::to_string(k) + " query " + std::to_string(i));
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (unsigned t = 0; t < kThreads; ++t) {
    EXPECT_TRUE(failures[t].empty()) << "thread " << t << ": " << failures[t].size()
                                     << " answers differ, first " << failures[t].front();
  }
  // stats() sums the threads' calls: each thread made one pass over a's queries.
  EXPECT_EQ(a.stats().locate_calls - mid.locate_calls, kThreads * calls_per_pass);
  // The span is into the Skin, not into a cache: unchanged by the queries in between.
  EXPECT_EQ(a.cell_spheres(some).data(), ids.data());
  EXPECT_EQ(std::vector<std::uint32_t>(ids.begin(), ids.end()), ids_copy);
}

// The same thread asking in another order (each query after a different predecessor, so the
// caches hold other cells) gets the same answers: an answer does not depend on the history.
TEST(SkinThreads, AnswersDoNotDependOnEarlierQueries) {
  test::Rng rng;
  const Skin sk(random_spheres(rng, 120, 5.0), {0.7});
  std::vector<Query> queries;
  for (int i = 0; i < 300; ++i)
    queries.push_back({test::uniform_point(rng, -1, 6), random_unit(rng)});
  std::vector<std::vector<std::uint64_t>> forward;
  for (const Query& q : queries) forward.push_back(answers(sk, q, false));
  for (std::size_t i = queries.size(); i-- > 0;)
    EXPECT_EQ(answers(sk, queries[i], false), forward[i]) << "query " << i;
}

}  // namespace
}  // namespace skinmesh
