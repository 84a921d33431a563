// The online colour appearance classifier (thesis 3.5): histograms, summed-volume boxes,
// Bhattacharyya distance, and the online Adaboost classifier on synthetic dressed people.
#include "rgbd_people/track/color_classifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include <map>

namespace rgbd_people::track {
namespace {

// ---- synthetic colour samples (portable: only mt19937 raw output is used) ---------------------

struct Outfit {
  cv::Vec3b shirt, trousers;  // BGR
};
const Outfit kA{{30, 30, 200}, {160, 60, 20}};      // red shirt, blue trousers
const Outfit kB{{235, 235, 235}, {25, 25, 25}};     // white shirt, black trousers
const Outfit kC{{40, 35, 190}, {20, 20, 20}};       // red shirt, black trousers (shares A's shirt)
const cv::Vec3b kSkin{120, 150, 210};

std::uint8_t noisy(std::mt19937& rng, int v, int amp) {
  const int n = static_cast<int>(rng() % static_cast<unsigned>(2 * amp + 1)) - amp;
  return static_cast<std::uint8_t>(std::clamp(v + n, 0, 255));
}
cv::Vec3b jitter(std::mt19937& rng, cv::Vec3b c, int amp) {
  return {noisy(rng, c[0], amp), noisy(rng, c[1], amp), noisy(rng, c[2], amp)};
}

/// 400 samples of a person: 50 % shirt, 40 % trousers, 10 % skin, with noise.
std::vector<cv::Vec3b> personSamples(const Outfit& o, std::mt19937& rng, int amp = 18) {
  std::vector<cv::Vec3b> s;
  for (int i = 0; i < 400; ++i) {
    const unsigned r = rng() % 10;
    s.push_back(jitter(rng, r < 5 ? o.shirt : (r < 9 ? o.trousers : kSkin), amp));
  }
  return s;
}
/// Background: grey walls, a brown floor and some random colours.
std::vector<cv::Vec3b> backgroundSamples(std::mt19937& rng) {
  std::vector<cv::Vec3b> s;
  for (int i = 0; i < 400; ++i) {
    const unsigned r = rng() % 10;
    if (r < 5)
      s.push_back(jitter(rng, {150, 150, 150}, 30));
    else if (r < 8)
      s.push_back(jitter(rng, {40, 80, 120}, 20));
    else
      s.push_back({static_cast<std::uint8_t>(rng() % 256), static_cast<std::uint8_t>(rng() % 256),
                   static_cast<std::uint8_t>(rng() % 256)});
  }
  return s;
}

ColorHistogram hist(const std::vector<cv::Vec3b>& s, ColorSpace space = ColorSpace::HSV, int bins = 16) {
  return ColorHistogram::fromBgr(s, space, bins);
}

// ---- histogram --------------------------------------------------------------------------------

TEST(ColorHistogram, SumsToOneAndBoxSumEqualsBruteForce) {
  std::mt19937 rng(7);
  for (ColorSpace space : {ColorSpace::RGB, ColorSpace::HSV, ColorSpace::Lab, ColorSpace::Luv}) {
    for (int bins : {2, 5, 16}) {
      const ColorHistogram h = hist(personSamples(kA, rng, 60), space, bins);
      ASSERT_FALSE(h.empty());
      EXPECT_EQ(h.samples(), 400u);
      EXPECT_EQ(h.bins(), bins);
      double total = 0.0;
      for (int i = 0; i < bins; ++i)
        for (int j = 0; j < bins; ++j)
          for (int k = 0; k < bins; ++k) total += h.at(i, j, k);
      EXPECT_NEAR(total, 1.0, 1e-5) << toString(space);
      EXPECT_NEAR(h.boxSum({0, 0, 0}, {bins - 1, bins - 1, bins - 1}), 1.0, 1e-5);
      EXPECT_EQ(h.at(-1, 0, 0), 0.0);
      EXPECT_EQ(h.at(0, bins, 0), 0.0);
      for (int t = 0; t < 200; ++t) {
        std::array<int, 3> lo{}, hi{};
        for (int c = 0; c < 3; ++c) {
          const int a = static_cast<int>(rng() % bins), b = static_cast<int>(rng() % bins);
          lo[c] = std::min(a, b);
          hi[c] = std::max(a, b);
        }
        double brute = 0.0;
        for (int i = lo[0]; i <= hi[0]; ++i)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int k = lo[2]; k <= hi[2]; ++k) brute += h.at(i, j, k);
        ASSERT_NEAR(h.boxSum(lo, hi), brute, 1e-5);
      }
      // Clamping and inverted boxes.
      EXPECT_NEAR(h.boxSum({-5, -5, -5}, {100, 100, 100}), 1.0, 1e-5);
      if (bins >= 4) {
        EXPECT_EQ(h.boxSum({3, 0, 0}, {1, bins - 1, bins - 1}), 0.0);
      }
    }
  }
}

TEST(ColorHistogram, KnownCellsPerSpace) {
  // Pure red in RGB, 4 bins: R=255 -> bin 3, G=B=0 -> bin 0.
  const std::vector<cv::Vec3b> red(10, cv::Vec3b(0, 0, 255));
  EXPECT_DOUBLE_EQ(ColorHistogram::fromBgr(red, ColorSpace::RGB, 4).at(3, 0, 0), 1.0);
  // HSV: hue of pure blue is 120 (of 180) -> 120 * 4 / 180 = bin 2; S=V=255 -> bin 3.
  const std::vector<cv::Vec3b> blue(10, cv::Vec3b(255, 0, 0));
  EXPECT_DOUBLE_EQ(ColorHistogram::fromBgr(blue, ColorSpace::HSV, 4).at(2, 3, 3), 1.0);
  // Half the samples in each of two cells.
  std::vector<cv::Vec3b> two(red);
  two.insert(two.end(), 10, cv::Vec3b(255, 255, 255));
  const ColorHistogram h = ColorHistogram::fromBgr(two, ColorSpace::RGB, 4);
  EXPECT_DOUBLE_EQ(h.at(3, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(h.at(3, 3, 3), 0.5);
}

TEST(ColorHistogram, ColourSpacesDifferAndNamesRoundTrip) {
  std::mt19937 rng(3);
  const std::vector<cv::Vec3b> s = personSamples(kA, rng, 40);
  const ColorSpace spaces[] = {ColorSpace::RGB, ColorSpace::HSV, ColorSpace::Lab, ColorSpace::Luv};
  std::vector<ColorHistogram> hs;
  for (ColorSpace sp : spaces) {
    EXPECT_EQ(colorSpaceFromString(toString(sp)), sp);
    hs.push_back(hist(s, sp));
  }
  for (std::size_t a = 0; a < hs.size(); ++a)
    for (std::size_t b = a + 1; b < hs.size(); ++b)
      EXPECT_GT(bhattacharyyaDistance(hs[a], hs[b]), 0.1) << toString(spaces[a]) << " vs " << toString(spaces[b]);
  EXPECT_STREQ(toString(ColorSpace::HSV), "hsv");
  try {
    colorSpaceFromString("HSV");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.source(), "color_classifier");
    EXPECT_NE(std::string(e.what()).find("HSV"), std::string::npos);
  }
}

TEST(ColorHistogram, BinsValidationEmptyAndSubsampling) {
  const std::vector<cv::Vec3b> s(5, cv::Vec3b(1, 2, 3));
  for (int bad : {-1, 0, 1, 65, 1000}) EXPECT_THROW(ColorHistogram::fromBgr(s, ColorSpace::HSV, bad), Error) << bad;
  EXPECT_NO_THROW(ColorHistogram::fromBgr(s, ColorSpace::HSV, 2));
  EXPECT_NO_THROW(ColorHistogram::fromBgr(s, ColorSpace::HSV, 64));
  EXPECT_THROW(ColorHistogram::fromBgr({}, ColorSpace::HSV, 1), Error);
  const ColorHistogram e = ColorHistogram::fromBgr({}, ColorSpace::HSV, 16);
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(e.boxSum({0, 0, 0}, {15, 15, 15}), 0.0);
  EXPECT_EQ(e.at(0, 0, 0), 0.0);
  // Evenly strided subset: 1000 samples, the first 300 red, 100 kept -> 30 % red.
  std::vector<cv::Vec3b> many;
  for (int i = 0; i < 1000; ++i) many.push_back(i < 300 ? cv::Vec3b(0, 0, 255) : cv::Vec3b(255, 255, 255));
  const ColorHistogram sub = ColorHistogram::fromBgr(many, ColorSpace::RGB, 4, 100);
  EXPECT_EQ(sub.samples(), 100u);
  EXPECT_NEAR(sub.at(3, 0, 0), 0.3, 1e-6);
  EXPECT_EQ(ColorHistogram::fromBgr(many, ColorSpace::RGB, 4, 0).samples(), 1000u);
  EXPECT_EQ(ColorHistogram::fromBgr(many, ColorSpace::RGB, 4, 5000).samples(), 1000u);
}

TEST(ColorHistogram, Bhattacharyya) {
  std::mt19937 rng(5);
  const ColorHistogram a = hist(personSamples(kA, rng));
  EXPECT_NEAR(bhattacharyyaDistance(a, a), 0.0, 1e-3);
  const ColorHistogram red = ColorHistogram::fromBgr({cv::Vec3b(0, 0, 255)}, ColorSpace::RGB, 8);
  const ColorHistogram white = ColorHistogram::fromBgr({cv::Vec3b(255, 255, 255)}, ColorSpace::RGB, 8);
  EXPECT_DOUBLE_EQ(bhattacharyyaDistance(red, white), 1.0);
  EXPECT_DOUBLE_EQ(bhattacharyyaDistance(red, ColorHistogram()), 1.0);
  const ColorHistogram b = hist(personSamples(kB, rng));
  const ColorHistogram c = hist(personSamples(kC, rng));
  const double ab = bhattacharyyaDistance(a, b), ac = bhattacharyyaDistance(a, c);
  EXPECT_GT(ab, ac);  // C shares A's shirt
  EXPECT_GT(ac, 0.3);
  EXPECT_LT(ab, 1.0 + 1e-12);
  EXPECT_THROW(bhattacharyyaDistance(red, a), Error);  // 8 vs 16 bins
}

// ---- classifier -------------------------------------------------------------------------------

ColorClassifierOptions defaults(ColorSpace space = ColorSpace::HSV) {
  ColorClassifierOptions o;
  o.color_space = space;
  return o;
}

/// Trains A vs `negatives` (fresh noisy samples each frame) for `frames` updates.
OnlineColorClassifier trainA(const ColorClassifierOptions& o, std::uint64_t seed, int frames,
                             const std::vector<Outfit>& negatives, bool background, std::uint32_t data_seed = 11) {
  OnlineColorClassifier c(o, seed);
  std::mt19937 rng(data_seed);
  const ColorSpace sp = o.color_space;
  for (int f = 0; f < frames; ++f) {
    const ColorHistogram pos = ColorHistogram::fromBgr(personSamples(kA, rng), sp, o.bins);
    std::vector<ColorHistogram> negs;
    for (const Outfit& n : negatives) negs.push_back(ColorHistogram::fromBgr(personSamples(n, rng), sp, o.bins));
    if (background)
      for (int k = 0; k < 2; ++k) negs.push_back(ColorHistogram::fromBgr(backgroundSamples(rng), sp, o.bins));
    std::vector<const ColorHistogram*> ptrs;
    for (const auto& h : negs) ptrs.push_back(&h);
    c.update(pos, ptrs);
  }
  return c;
}

TEST(OnlineColorClassifier, SeparatesTwoDifferentlyDressedPeople) {
  for (ColorSpace sp : {ColorSpace::HSV, ColorSpace::RGB, ColorSpace::Lab, ColorSpace::Luv}) {
    const ColorClassifierOptions o = defaults(sp);
    const OnlineColorClassifier c = trainA(o, 42, 5, {kB}, false);
    EXPECT_EQ(c.updates(), 5u);
    std::mt19937 fresh(999);  // samples never seen in training
    for (int t = 0; t < 5; ++t) {
      const double ca = c.confidence(ColorHistogram::fromBgr(personSamples(kA, fresh), sp, o.bins));
      const double cb = c.confidence(ColorHistogram::fromBgr(personSamples(kB, fresh), sp, o.bins));
      if (t == 0) std::printf("%s: confidence A %.3f, B %.3f\n", toString(sp), ca, cb);
      EXPECT_GT(ca, 0.5) << toString(sp);
      EXPECT_LT(cb, -0.5) << toString(sp);
      EXPECT_LE(ca, 1.0);
      EXPECT_GE(cb, -1.0);
    }
    const auto top = c.topFeatures(3);
    ASSERT_EQ(top.size(), 3u);
    EXPECT_GE(top[0].alpha, top[1].alpha);
    EXPECT_GE(top[1].alpha, top[2].alpha);
    EXPECT_GT(top[2].alpha, 0.0);
    for (const auto& f : top)
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_LE(0, f.lo[ch]);
        EXPECT_LE(f.lo[ch], f.hi[ch]);
        EXPECT_LT(f.hi[ch], o.bins);
      }
    EXPECT_EQ(c.topFeatures(1000).size(), static_cast<std::size_t>(o.selectors));
  }
}

TEST(OnlineColorClassifier, OtherDetectionsAsNegativesWidenTheMargin) {
  // Thesis Fig. 3.11: with the other people as negatives the classifier keys on what distinguishes
  // the target (A's blue trousers, since C shares A's red shirt); with background negatives only it
  // learns "red shirt" and scores C high as well.
  const ColorClassifierOptions o = defaults();
  const OnlineColorClassifier people = trainA(o, 42, 10, {kB, kC}, false);
  const OnlineColorClassifier backgr = trainA(o, 42, 10, {}, true);
  std::mt19937 fresh(2024);
  double m_people = 0.0, m_backgr = 0.0;
  const int trials = 10;
  for (int t = 0; t < trials; ++t) {
    const ColorHistogram a = hist(personSamples(kA, fresh)), b = hist(personSamples(kB, fresh)),
                         c = hist(personSamples(kC, fresh));
    m_people += people.confidence(a) - std::max(people.confidence(b), people.confidence(c));
    m_backgr += backgr.confidence(a) - std::max(backgr.confidence(b), backgr.confidence(c));
  }
  m_people /= trials;
  m_backgr /= trials;
  std::printf("margin with people negatives %.3f, background negatives %.3f\n", m_people, m_backgr);
  EXPECT_GT(m_people, 1.0);
  EXPECT_GT(m_people, m_backgr + 0.3) << "people " << m_people << " background " << m_backgr;
}

TEST(OnlineColorClassifier, DeterministicPerSeed) {
  const ColorClassifierOptions o = defaults();
  const OnlineColorClassifier c1 = trainA(o, 7, 4, {kB, kC}, true);
  const OnlineColorClassifier c2 = trainA(o, 7, 4, {kB, kC}, true);
  const OnlineColorClassifier c3 = trainA(o, 8, 4, {kB, kC}, true);
  std::mt19937 rng(1);
  int differ = 0;
  for (int t = 0; t < 6; ++t) {
    const ColorHistogram h = hist(t % 2 ? personSamples(kC, rng) : backgroundSamples(rng));
    EXPECT_EQ(c1.confidence(h), c2.confidence(h));
    if (c1.confidence(h) != c3.confidence(h)) ++differ;
  }
  EXPECT_GE(differ, 5);
  const auto f1 = c1.topFeatures(5), f3 = c3.topFeatures(5);
  ASSERT_EQ(f1.size(), 5u);
  bool same_boxes = true;
  for (std::size_t i = 0; i < 5; ++i) same_boxes = same_boxes && f1[i].lo == f3[i].lo && f1[i].hi == f3[i].hi;
  EXPECT_FALSE(same_boxes);
}

TEST(OnlineColorClassifier, EmptyHistogramsAreIgnored) {
  const ColorClassifierOptions o = defaults();
  OnlineColorClassifier c(o, 1);
  std::mt19937 rng(2);
  const ColorHistogram a = hist(personSamples(kA, rng)), b = hist(personSamples(kB, rng));
  const ColorHistogram empty = ColorHistogram::fromBgr({}, ColorSpace::HSV, 16);
  EXPECT_EQ(c.confidence(a), 0.0);  // untrained
  EXPECT_TRUE(c.topFeatures(3).empty());
  c.update(empty, {&empty, nullptr});
  EXPECT_EQ(c.updates(), 0u);
  EXPECT_EQ(c.confidence(a), 0.0);
  c.update(a, {&b, &empty});
  EXPECT_EQ(c.updates(), 1u);
  EXPECT_GT(c.confidence(a), 0.0);
  EXPECT_LT(c.confidence(b), 0.0);
  EXPECT_EQ(c.confidence(empty), 0.0);
  EXPECT_EQ(c.confidence(ColorHistogram()), 0.0);
  // A histogram of other bins is an error, not a silent wrong answer.
  const ColorHistogram other = ColorHistogram::fromBgr(personSamples(kA, rng), ColorSpace::HSV, 8);
  EXPECT_THROW(c.update(other, {&b}), Error);
  EXPECT_THROW(c.confidence(other), Error);
  // The classifier moves with its state.
  OnlineColorClassifier moved(std::move(c));
  EXPECT_GT(moved.confidence(a), 0.0);
}

TEST(OnlineColorClassifier, OptionsValidationNamesTheKey) {
  struct Case {
    const char* key;
    void (*set)(ColorClassifierOptions&);
  };
  const Case cases[] = {
      {"color_space", [](ColorClassifierOptions& o) { o.color_space = static_cast<ColorSpace>(99); }},
      {"bins", [](ColorClassifierOptions& o) { o.bins = 1; }},
      {"bins", [](ColorClassifierOptions& o) { o.bins = 65; }},
      {"weak_classifiers", [](ColorClassifierOptions& o) { o.weak_classifiers = 0; }},
      {"selectors", [](ColorClassifierOptions& o) { o.selectors = 0; }},
      {"selectors", [](ColorClassifierOptions& o) { o.selectors = 251; }},
      {"max_samples", [](ColorClassifierOptions& o) { o.max_samples = -1; }},
      {"replace_per_update", [](ColorClassifierOptions& o) { o.replace_per_update = -1; }},
      {"replace_per_update", [](ColorClassifierOptions& o) { o.replace_per_update = 201; }},
  };
  EXPECT_NO_THROW(ColorClassifierOptions().validate());
  for (const Case& k : cases) {
    ColorClassifierOptions o;
    k.set(o);
    try {
      OnlineColorClassifier c(o, 1);
      FAIL() << k.key << ": no throw";
    } catch (const Error& e) {
      EXPECT_EQ(e.source(), "color_classifier");
      EXPECT_EQ(std::string(e.what()).rfind(std::string("color_classifier: ") + k.key + ":", 0), 0u) << e.what();
    }
  }
  ColorClassifierOptions edge;
  edge.bins = 2;
  edge.weak_classifiers = 3;
  edge.selectors = 3;
  edge.replace_per_update = 0;
  EXPECT_NO_THROW(OnlineColorClassifier(edge, 1));
}

TEST(OnlineColorClassifier, SmallPoolsAndManyUpdatesStayBounded) {
  // Long runs: importance clamping and forgetting keep the confidence finite and the separation.
  ColorClassifierOptions o = defaults();
  o.weak_classifiers = 40;
  o.selectors = 10;
  o.replace_per_update = 5;
  const OnlineColorClassifier c = trainA(o, 3, 200, {kB}, true);
  std::mt19937 fresh(77);
  const double ca = c.confidence(hist(personSamples(kA, fresh)));
  const double cb = c.confidence(hist(personSamples(kB, fresh)));
  EXPECT_TRUE(std::isfinite(ca));
  EXPECT_GT(ca, 0.5);
  EXPECT_LT(cb, -0.5);
}

TEST(OnlineColorClassifier, SeparatesThePeopleOfASyntheticGroup) {
  // The synthetic world's KTP "group, still robot" scene at half resolution: each person's colour
  // samples are the colour pixels inside its true mask. One classifier per person, trained on the even
  // frames with the other people as negatives, must rank its own person first on the odd frames.
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.5;
  // Frames 200-259: all five people of the group are in view (they enter during the first seconds).
  sim::World world(sim::builtinScenario("ktp-group-still", 1), config, 1, 260);
  const ColorClassifierOptions o = defaults();
  std::map<int, OnlineColorClassifier> classifiers;
  int checked = 0, ranked_first = 0;
  sim::WorldFrame wf;
  for (int index = 0; world.next(wf); ++index) {
    if (index < 200) continue;
    const cv::Mat& color = wf.sensor.frame.color;
    const cv::Mat& person = wf.sensor.person;
    ASSERT_EQ(color.size(), person.size());
    std::map<int, std::vector<cv::Vec3b>> samples;
    for (int v = 0; v < person.rows; ++v)
      for (int u = 0; u < person.cols; ++u)
        if (const int id = person.at<std::uint16_t>(v, u)) samples[id].push_back(color.at<cv::Vec3b>(v, u));
    std::map<int, ColorHistogram> hists;
    for (const auto& [id, s] : samples)
      if (s.size() >= 150) hists.emplace(id, ColorHistogram::fromBgr(s, ColorSpace::HSV, o.bins, o.max_samples));
    if (hists.size() < 2) continue;
    if (index % 2 == 0) {
      for (const auto& [id, h] : hists) {
        std::vector<const ColorHistogram*> negs;
        for (const auto& [other, g] : hists)
          if (other != id) negs.push_back(&g);
        classifiers.try_emplace(id, o, 100 + id).first->second.update(h, negs);
      }
    } else {
      for (const auto& [id, c] : classifiers) {
        if (!hists.count(id) || c.updates() < 3) continue;
        const double own = c.confidence(hists.at(id));
        bool first = true;
        for (const auto& [other, g] : hists)
          if (other != id && c.confidence(g) >= own) first = false;
        ++checked;
        ranked_first += first;
      }
    }
  }
  std::printf("synthetic group: %d of %d (classifier, frame) pairs rank their own person first, %zu people\n",
              ranked_first, checked, classifiers.size());
  ASSERT_GE(checked, 100);
  EXPECT_EQ(classifiers.size(), 5u);
  EXPECT_GE(ranked_first, checked * 9 / 10);
}

}  // namespace
}  // namespace rgbd_people::track
