// CMC / rank-1 / nAUC on hand-made rankings (per-subject averaging as the thesis does), the
// multi-frame vote with its ties, and the CMC plot.
#include "rgbd_people/eval/reid_eval.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people::eval {
namespace {

ReidProbe probe(int truth, int sequence, std::vector<int> ranking, std::vector<double> distances = {}) {
  ReidProbe p;
  p.truth = truth;
  p.sequence = sequence;
  p.ranking = std::move(ranking);
  p.distances = distances.empty() ? std::vector<double>(p.ranking.size(), 1.0) : std::move(distances);
  return p;
}

TEST(ReidScores, CmcRankOneAndNaucArePerSubjectAverages) {
  // Subject 1: three frames ranked 1st, 1st, 2nd (sequence 10: two right, 11: the 2nd one);
  // subject 2: one frame ranked 3rd.
  const std::vector<ReidProbe> probes{probe(1, 10, {1, 2, 3}), probe(1, 10, {1, 3, 2}), probe(1, 11, {2, 1, 3}),
                                      probe(2, 20, {3, 1, 2})};
  const ReidScores s = scoreReid(probes, {3, 1, 2});
  // Per subject: [2/3, 1, 1] and [0, 0, 1] -> mean [1/3, 1/2, 1]. Frame-averaged rank-1 would be 1/2.
  ASSERT_EQ(s.cmc.size(), 3u);
  EXPECT_DOUBLE_EQ(s.cmc[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.cmc[1], 0.5);
  EXPECT_DOUBLE_EQ(s.cmc[2], 1.0);
  EXPECT_DOUBLE_EQ(s.rank1, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.nauc, 11.0 / 18.0);
  EXPECT_EQ(s.probes, 4u);
  EXPECT_EQ(s.sequences, 3u);
  EXPECT_DOUBLE_EQ(s.rank1_per_subject.at(1), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.rank1_per_subject.at(2), 0.0);
  EXPECT_DOUBLE_EQ(s.mean_rank_per_subject.at(1), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.mean_rank_per_subject.at(2), 3.0);
  // Votes: sequence 10 -> 1 (right), 11 -> 2 (wrong), 20 -> 3 (wrong): subject 1 1/2, subject 2 0.
  EXPECT_DOUBLE_EQ(s.rank1_multi_per_subject.at(1), 0.5);
  EXPECT_DOUBLE_EQ(s.rank1_multi_per_subject.at(2), 0.0);
  EXPECT_DOUBLE_EQ(s.rank1_multi, 0.25);
  EXPECT_EQ(s.rank1_multi_per_subject.count(3), 0u);  // no probes of subject 3
}

TEST(ReidScores, PerfectAndEmptyRankings) {
  const ReidScores perfect = scoreReid({probe(4, 0, {4, 5}), probe(5, 1, {5, 4})}, {4, 5});
  EXPECT_EQ(perfect.cmc, (std::vector<double>{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(perfect.nauc, 1.0);
  EXPECT_DOUBLE_EQ(perfect.rank1_multi, 1.0);
  // An empty ranking is wrong at every rank; its rank counts as N + 1.
  const ReidScores empty = scoreReid({probe(4, 0, {}), probe(4, 0, {5, 4})}, {4, 5});
  EXPECT_EQ(empty.cmc, (std::vector<double>{0.0, 0.5}));
  EXPECT_DOUBLE_EQ(empty.nauc, 0.25);
  EXPECT_DOUBLE_EQ(empty.mean_rank_per_subject.at(4), (3.0 + 2.0) / 2.0);
  EXPECT_DOUBLE_EQ(empty.rank1_multi, 0.0);  // the only vote is 5
  // No probes: zero scores over the gallery's ranks.
  const ReidScores none = scoreReid({}, {1, 2, 3});
  EXPECT_EQ(none.cmc, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(none.probes, 0u);
}

TEST(ReidScores, BadInputThrows) {
  EXPECT_THROW(scoreReid({probe(9, 0, {1, 2})}, {1, 2}), Error);
  EXPECT_THROW(scoreReid({probe(1, 0, {1})}, {}), Error);
}

TEST(VoteSequence, MajorityThenSummedDistanceThenLowerId) {
  const ReidProbe a1 = probe(0, 0, {7, 1}, {100.0, 200.0}), a2 = probe(0, 0, {7, 1}, {100.0, 200.0});
  const ReidProbe b1 = probe(0, 0, {1, 7}, {0.0, 1.0});
  EXPECT_EQ(voteSequence({&a1, &a2, &b1}), 7);  // two votes beat a closer single one
  const ReidProbe c1 = probe(0, 0, {2, 6}, {1.0, 2.0}), c2 = probe(0, 0, {2, 6}, {1.0, 2.0});
  const ReidProbe d1 = probe(0, 0, {6, 2}, {0.5, 2.0}), d2 = probe(0, 0, {6, 2}, {0.4, 2.0});
  EXPECT_EQ(voteSequence({&c1, &d1, &c2, &d2}), 6);  // 2 votes each: summed 0.9 < 2
  const ReidProbe e1 = probe(0, 0, {5}, {1.0}), e2 = probe(0, 0, {3}, {1.0});
  EXPECT_EQ(voteSequence({&e1, &e2}), 3);  // full tie: lower id
  EXPECT_EQ(voteSequence({}), -1);
  const ReidProbe none = probe(0, 0, {});
  EXPECT_EQ(voteSequence({&none}), -1);
}

TEST(CmcPlot, WritesAPngWithTheCurves) {
  const std::string dir = test::tempDir();
  const std::string path = dir + "/cmc.png";
  writeCmcPlot(path, {{"sift", {0.5, 0.8, 1.0}}, {"brief", {0.3, 0.6, 0.9}}}, "CMC");
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  // The first curve's colour (BGR 180,119,31) is drawn somewhere.
  cv::Mat mask;
  cv::inRange(img, cv::Scalar(175, 114, 26), cv::Scalar(185, 124, 36), mask);
  EXPECT_GT(cv::countNonZero(mask), 50);
  EXPECT_THROW(writeCmcPlot(dir + "/cmc.unknown-extension", {{"x", {1.0}}}, "t"), Error);
}

}  // namespace
}  // namespace rgbd_people::eval
