// HOTA (Luiten et al., IJCV 2021) with TrackEval's definitions, on hand-made sequences whose values are
// worked out here from the paper's formulas: DetA = |TP| / (|TP| + |FN| + |FP|), AssA = mean over the
// TPs c of |TPA(c)| / (|TPA(c)| + |FNA(c)| + |FPA(c)|), HOTA = sqrt(DetA AssA), all averaged over
// alpha = 0.05, ..., 0.95 (a TP needs similarity >= alpha).
#include "rgbd_people/eval/hota.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rgbd_people/core/error.h"
#include "support/test_support.h"

using namespace rgbd_people;
using namespace rgbd_people::eval;

namespace {

// One ground-truth object (id 1) over `n` frames; frame k has the hypotheses ids[k] with similarity sim.
std::vector<HotaFrame> oneObject(int n, const std::vector<std::vector<int>>& ids, double sim) {
  std::vector<HotaFrame> out;
  for (int k = 0; k < n; ++k) {
    HotaFrame f;
    f.truth = {1};
    f.hypotheses = ids[std::size_t(k)];
    f.similarity = Eigen::MatrixXd::Constant(1, Eigen::Index(f.hypotheses.size()), sim);
    out.push_back(f);
  }
  return out;
}

std::vector<std::vector<int>> repeat(int n, std::vector<int> ids) { return std::vector<std::vector<int>>(std::size_t(n), ids); }

}  // namespace

TEST(Hota, TheAlphasAreNineteenStepsOfFivePercent) {
  ASSERT_EQ(hotaAlphas().size(), 19u);
  EXPECT_DOUBLE_EQ(hotaAlphas().front(), 0.05);
  EXPECT_DOUBLE_EQ(hotaAlphas().back(), 0.95);
}

// The paper's Fig. 1 situations: one ground-truth trajectory of 10 frames. Tracker A finds the first
// half with one id: DetA = 5 / (5 + 5) = 0.5, AssA = 5 / (5 + 5 + 0) = 0.5, HOTA = 0.5 (MOTA 50 %,
// IDF1 67 %). Tracker B finds every frame but with two ids of 5 frames each: DetA = 1, each TP's
// TPA = 5, FNA = 5, FPA = 0, so AssA = 0.5 and HOTA = sqrt(0.5) = 0.707 (MOTA 90 %, IDF1 50 %).
TEST(Hota, ThePapersHalfDetectedAndSplitTrajectories) {
  std::vector<std::vector<int>> a = repeat(5, {7});
  for (int k = 0; k < 5; ++k) a.push_back({});
  const HotaMetrics ha = computeHota(oneObject(10, a, 1.0));
  EXPECT_DOUBLE_EQ(ha.DetA, 0.5);
  EXPECT_DOUBLE_EQ(ha.AssA, 0.5);
  EXPECT_DOUBLE_EQ(ha.HOTA, 0.5);
  EXPECT_DOUBLE_EQ(ha.DetRe, 0.5);
  EXPECT_DOUBLE_EQ(ha.DetPr, 1.0);
  EXPECT_DOUBLE_EQ(ha.AssRe, 0.5);  // TPA / (TPA + FNA) = 5 / 10
  EXPECT_DOUBLE_EQ(ha.AssPr, 1.0);  // TPA / (TPA + FPA) = 5 / 5
  EXPECT_DOUBLE_EQ(ha.LocA, 1.0);

  std::vector<std::vector<int>> b = repeat(5, {7});
  for (int k = 0; k < 5; ++k) b.push_back({8});
  const HotaMetrics hb = computeHota(oneObject(10, b, 1.0));
  EXPECT_DOUBLE_EQ(hb.DetA, 1.0);
  EXPECT_DOUBLE_EQ(hb.AssA, 0.5);
  EXPECT_NEAR(hb.HOTA, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(hb.AssRe, 0.5);
  EXPECT_DOUBLE_EQ(hb.AssPr, 1.0);
  EXPECT_GT(hb.HOTA, ha.HOTA);  // HOTA ranks B above A, as the paper argues

  // Both sequences together: TP 15, FN 5 -> DetA 0.75; AssA = (0.5 x 5 + 0.5 x 10) / 15 = 0.5.
  const HotaMetrics both = combineHota({ha, hb});
  EXPECT_DOUBLE_EQ(both.DetA, 0.75);
  EXPECT_DOUBLE_EQ(both.AssA, 0.5);
  EXPECT_NEAR(both.HOTA, std::sqrt(0.375), 1e-12);
}

// Localisation: a perfect trajectory with similarity 0.52 is a TP for alpha <= 0.50 (10 of the 19
// thresholds: HOTA 1 there) and nothing above (HOTA 0, LocA 1 by TrackEval's convention for no TP):
// HOTA = 10 / 19, LocA = (10 x 0.52 + 9 x 1) / 19, HOTA(0) = 1, LocA(0) = 0.52.
TEST(Hota, LocalisationThresholdsAverageOverAlpha) {
  const HotaMetrics h = computeHota(oneObject(4, repeat(4, {3}), 0.52));
  EXPECT_NEAR(h.HOTA, 10.0 / 19.0, 1e-12);
  EXPECT_NEAR(h.DetA, 10.0 / 19.0, 1e-12);
  EXPECT_NEAR(h.AssA, 10.0 / 19.0, 1e-12);
  EXPECT_NEAR(h.LocA, (10 * 0.52 + 9) / 19.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.HOTA0, 1.0);
  EXPECT_DOUBLE_EQ(h.LocA0, 0.52);
  EXPECT_DOUBLE_EQ(h.HOTALocA0, 0.52);
  EXPECT_EQ(h.tp[9], 4.0);   // alpha 0.50
  EXPECT_EQ(h.tp[10], 0.0);  // alpha 0.55
  EXPECT_EQ(h.fn[10], 4.0);
  EXPECT_EQ(h.fp[10], 4.0);
}

// Two objects over 4 frames whose hypotheses swap halfway: every frame is detected (DetA 1) but each
// TP's pair shares 2 of its 4 + 4 frames: AssA = 2 / (4 + 4 - 2) = 1/3, AssRe = AssPr = 2 / 4.
TEST(Hota, SwappedIdentitiesHalveAssociation) {
  std::vector<HotaFrame> frames;
  for (int k = 0; k < 4; ++k) {
    HotaFrame f;
    f.truth = {1, 2};
    f.hypotheses = {10, 20};
    f.similarity = k < 2 ? (Eigen::MatrixXd(2, 2) << 1, 0, 0, 1).finished() : (Eigen::MatrixXd(2, 2) << 0, 1, 1, 0).finished();
    frames.push_back(f);
  }
  const HotaMetrics h = computeHota(frames);
  EXPECT_DOUBLE_EQ(h.DetA, 1.0);
  EXPECT_NEAR(h.AssA, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(h.HOTA, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(h.AssRe, 0.5);
  EXPECT_DOUBLE_EQ(h.AssPr, 0.5);
}

// The per-frame matching maximises global alignment x similarity, not the similarity alone: a
// one-frame hypothesis (id 9) with a higher IoU (0.95) than the object's ten-frame track (id 5, IoU 0.88)
// loses frame 5 to it. Worked out: A(1, 5) = 9.48 / (20 - 9.48) = 0.90, A(1, 9) = 0.52 / (11 - 0.52) =
// 0.05, so 0.90 x 0.88 > 0.05 x 0.95. For alpha <= 0.85 (17 thresholds): TP 10, FP 1 -> DetA 10/11,
// AssA 1; for 0.90 and 0.95 nothing matches. HOTA = 17/19 sqrt(10/11).
TEST(Hota, MatchingFollowsTheGlobalAlignment) {
  std::vector<HotaFrame> frames;
  for (int k = 0; k < 10; ++k) {
    HotaFrame f;
    f.truth = {1};
    if (k == 5) {
      f.hypotheses = {5, 9};
      f.similarity = (Eigen::MatrixXd(1, 2) << 0.88, 0.95).finished();
    } else {
      f.hypotheses = {5};
      f.similarity = Eigen::MatrixXd::Constant(1, 1, 0.88);
    }
    frames.push_back(f);
  }
  const HotaMetrics h = computeHota(frames);
  EXPECT_EQ(h.tp[0], 10.0);
  EXPECT_EQ(h.fp[0], 1.0);
  EXPECT_NEAR(h.deta[16], 10.0 / 11.0, 1e-12);  // alpha 0.85
  EXPECT_NEAR(h.assa[16], 1.0, 1e-12);
  EXPECT_EQ(h.tp[17], 0.0);                     // alpha 0.90
  EXPECT_NEAR(h.HOTA, 17.0 / 19.0 * std::sqrt(10.0 / 11.0), 1e-12);
  EXPECT_NEAR(h.LocA, (17 * 0.88 + 2) / 19.0, 1e-12);
}

TEST(Hota, EmptySequencesAndBadInput) {
  std::vector<HotaFrame> only_truth = oneObject(3, repeat(3, {}), 1.0);
  const HotaMetrics h = computeHota(only_truth);
  EXPECT_EQ(h.HOTA, 0.0);
  EXPECT_EQ(h.fn[0], 3.0);
  EXPECT_EQ(h.LocA, 1.0);
  EXPECT_EQ(computeHota({}).HOTA, 0.0);
  HotaFrame bad;
  bad.truth = {1, 1};
  bad.hypotheses = {2};
  bad.similarity = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_NE(test::errorOf([&] { computeHota({bad}); }).find("truth id repeats"), std::string::npos);
  bad.truth = {1};
  EXPECT_NE(test::errorOf([&] { computeHota({bad}); }).find("similarity is 2 x 1"), std::string::npos);
  bad.similarity = Eigen::MatrixXd::Constant(1, 1, 1.5);
  EXPECT_NE(test::errorOf([&] { computeHota({bad}); }).find("outside [0, 1]"), std::string::npos);
}

// The similarities of MOT frames: 2D the IoU, 3D 1 - d / max_distance; don't-care truth and the
// hypothesis on it are removed first.
TEST(Hota, SimilaritiesOfBoxesAndGroundPositions) {
  MotFrame f;
  f.frame = 0;
  MotObject t;
  t.id = 1;
  t.box = cv::Rect2d(0, 0, 10, 10);
  t.ground = Eigen::Vector2d(0, 0);
  MotObject h = t;
  h.id = 5;
  h.box = cv::Rect2d(5, 0, 10, 10);      // IoU 50 / 150
  h.ground = Eigen::Vector2d(0.15, 0);  // 0.15 m of 0.3
  MotObject dc = t;
  dc.id = 2;
  dc.dont_care = true;
  dc.box = cv::Rect2d(100, 100, 10, 10);
  dc.ground = Eigen::Vector2d(5, 5);
  MotObject on_dc = dc;
  on_dc.id = 6;
  on_dc.dont_care = false;
  f.truth = {t, dc};
  f.hypotheses = {h, on_dc};
  MotOptions o2;
  const std::vector<HotaFrame> b = hotaFrames({f}, o2);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].truth, std::vector<int>{1});
  ASSERT_EQ(b[0].hypotheses, std::vector<int>{5});
  EXPECT_NEAR(b[0].similarity(0, 0), 1.0 / 3.0, 1e-12);
  MotOptions o3;
  o3.mode = MotMode::Position3D;
  const std::vector<HotaFrame> g = hotaFrames({f}, o3);
  EXPECT_NEAR(g[0].similarity(0, 0), 0.5, 1e-12);
}
