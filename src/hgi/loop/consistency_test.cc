// The temporal consistency test: a revisit's queries match neighbouring stored frames one
// after another; a look-alike's match jumps elsewhere and breaks the chain.

#include "hgi/loop/consistency.h"

#include <gtest/gtest.h>

#include <vector>

#include "hgi/loop/hgi_loop_detector.h"

namespace hgi::loop {
namespace {

TEST(ConsistencyFilter, ThreeChainingQueriesPassFromTheThird) {
  ConsistencyFilter filter({3, 30});
  // A revisit driven at the first pass's speed: matches 3 frames apart.
  EXPECT_FALSE(filter.update(100));
  EXPECT_FALSE(filter.update(103));
  EXPECT_TRUE(filter.update(106));
  EXPECT_TRUE(filter.update(109));
  // A jump of more than 30 frames starts a new chain; no match breaks it.
  EXPECT_FALSE(filter.update(400));
  EXPECT_FALSE(filter.update(403));
  EXPECT_FALSE(filter.update(-1));
  EXPECT_FALSE(filter.update(406));
  // 30 frames apart still chains (a revisit three times as fast as the first pass).
  EXPECT_FALSE(filter.update(436));
  EXPECT_TRUE(filter.update(466));
}

TEST(ConsistencyFilter, AChainSurvivesTheQueriesWithoutACandidateItAllows) {
  ConsistencyFilter filter({3, 30, 1});
  EXPECT_FALSE(filter.update(100));
  EXPECT_FALSE(filter.update(-1));  // one view fails the verification: the chain waits
  EXPECT_FALSE(filter.update(106));
  EXPECT_TRUE(filter.update(109));  // third of the chain (the failed query does not count)
  EXPECT_FALSE(filter.update(-1));
  EXPECT_TRUE(filter.update(115));
  // Two in a row are more than it allows: a new chain.
  EXPECT_FALSE(filter.update(-1));
  EXPECT_FALSE(filter.update(-1));
  EXPECT_FALSE(filter.update(121));
  EXPECT_FALSE(filter.update(124));
  EXPECT_TRUE(filter.update(127));
  // A candidate elsewhere is no miss: it breaks the chain as without misses.
  EXPECT_FALSE(filter.update(700));
  EXPECT_FALSE(filter.update(130));
  // With none allowed, one query without a candidate breaks the chain.
  ConsistencyFilter strict({3, 30, 0});
  EXPECT_FALSE(strict.update(100));
  EXPECT_FALSE(strict.update(-1));
  EXPECT_FALSE(strict.update(106));
  EXPECT_FALSE(strict.update(109));
  EXPECT_TRUE(strict.update(112));
}

TEST(ConsistencyFilter, OneQueryIsNoTest) {
  ConsistencyFilter filter({1, 30});
  EXPECT_TRUE(filter.update(100));
  EXPECT_TRUE(filter.update(900));
  EXPECT_FALSE(filter.update(-1));
}

// Hand-made words (50 words a place): the revisit of places 3, 4, 5 is a loop from its second
// query with a two-query test; a single look-alike query (place 9 between new places) never is.
bow::BowVector Place(int p) {
  std::vector<bow::WordWeight> items;
  for (int i = 0; i < 50; ++i) items.push_back({static_cast<bow::WordId>(p * 50 + i), 1.0 / 50});
  return bow::BowVector::FromUnsorted(std::move(items), false);
}

TEST(HgiLoopDetector, ConsistencyDelaysARevisitAndDropsALoneMatch) {
  HgiLoopSettings settings;
  settings.consistency = {2, 30};
  HgiLoopDetector detector(bow::Scoring::kL1, bow::Scoring::kL1, settings);
  std::size_t frame = 1;
  const auto query = [&](int place) {
    LoopWords w;
    w.frame = frame;
    w.geometric = w.salient = Place(place);
    frame += 3;
    return detector.process(w);
  };
  for (int p = 0; p < 20; ++p) EXPECT_FALSE(query(p).accepted);
  const LoopQuery first = query(3), second = query(4), third = query(5);
  EXPECT_EQ(first.match, 1 + 3 * 3);
  EXPECT_FALSE(first.accepted);  // alone so far
  EXPECT_FALSE(first.eligible);
  EXPECT_TRUE(second.accepted);
  EXPECT_EQ(second.match, 1 + 4 * 3);
  EXPECT_TRUE(third.accepted);
  for (int p = 100; p < 103; ++p) query(p);  // new places: no match above zero score
  const LoopQuery lone = query(9);
  EXPECT_EQ(lone.match, 1 + 9 * 3);
  EXPECT_FALSE(lone.accepted);
}

}  // namespace
}  // namespace hgi::loop
