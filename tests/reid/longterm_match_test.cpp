// Long-term re-identification: Point Cloud Matching (thesis 4.2.3, eqs. 4.7-4.8): voxel grid, exact
// nearest neighbours, ICP, fitness, own model vs another body's, the no-warp ablation.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid {
namespace {

Cloud randomCloud(std::size_t n, unsigned seed, float extent = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) c.emplace_back(u(rng), 2 * u(rng), 0.3f * u(rng));
  return c;
}

TEST(LongTermVoxelGrid, OneCentroidPerOccupiedCube) {
  const Cloud c = {{0.01f, 0.01f, 0.01f}, {0.03f, 0.03f, 0.03f}, {0.11f, 0.0f, 0.0f}, {std::nanf(""), 0, 0}};
  const Cloud v = voxelGrid(c, 0.1);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0].x(), 0.02f, 1e-6);
  EXPECT_NEAR(v[1].x(), 0.11f, 1e-6);
  EXPECT_EQ(voxelGrid(c, 0).size(), 3u);
  const Cloud r = randomCloud(20000, 3);
  const Cloud g = voxelGrid(r, 0.05);
  EXPECT_LT(g.size(), r.size());
  EXPECT_GT(g.size(), 1000u);
}

TEST(LongTermCloudModel, NearestIsExact) {
  const Cloud model_pts = randomCloud(3000, 1);
  for (double cell : {0.01, 0.03, 0.2}) {
    const CloudModel m(model_pts, cell);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f);
    for (int q = 0; q < 300; ++q) {
      const Eigen::Vector3f x(u(rng), u(rng), u(rng) * 0.4f);
      float best = 1e9f;
      std::size_t bi = 0;
      for (std::size_t i = 0; i < model_pts.size(); ++i) {
        const float d = (model_pts[i] - x).norm();
        if (d < best) best = d, bi = i;
      }
      const auto [j, d] = m.nearest(x);
      EXPECT_NEAR(d, best, 1e-6) << "cell " << cell;
      EXPECT_NEAR((model_pts[j] - x).norm(), best, 1e-6);
      // bounded queries: the same answer within the bound, none beyond it
      const auto [jb, db] = m.nearest(x, 0.05f);
      if (best <= 0.05f) {
        EXPECT_NEAR(db, best, 1e-6);
      } else {
        EXPECT_EQ(jb, CloudModel::kNone);
        EXPECT_TRUE(std::isinf(db));
      }
      (void)bi;
    }
  }
  const CloudModel m(model_pts, 0.03);
  EXPECT_NEAR(m.nearest(Eigen::Vector3f(1e9f, 0, 0)).second, 1e9f - 1.0f, 1e3f);  // far outside the grid
  EXPECT_EQ(m.nearest(Eigen::Vector3f(1e9f, 0, 0), 1.0f).first, CloudModel::kNone);
  // The bounded fitness counts far points at the bound; a contained cloud scores 0 either way.
  const Cloud far = {Eigen::Vector3f(0, 0, 10)};
  EXPECT_NEAR(fitness(far, m, 0.1), 0.1, 1e-7);
  EXPECT_GT(fitness(far, m), 9.0);
  EXPECT_EQ(fitness(model_pts, m, 0.1), 0.0);
  EXPECT_THROW(fitness(far, m, -1.0), Error);
  EXPECT_THROW(CloudModel(Cloud{}, 0.03), Error);
  EXPECT_THROW(CloudModel(Cloud{{0, 0, std::nanf("")}}, 0.03), Error);
  EXPECT_THROW(CloudModel(model_pts, 0.0), Error);
  CloudModel empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_THROW(fitness(model_pts, empty), Error);
}

TEST(LongTermFitness, ZeroForACloudContainedInTheModel) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const auto view = test::renderBody(shape, test::placed(test::bentAngles(), 2.5, 0.0, test::kPi));
  const StandardPose sp = StandardPose::fromSkeleton(view.skeleton, o);
  const Cloud model_pts = toStandardPose(view.points, segmentBody(view.points, view.skeleton, o), view.skeleton, sp, o);
  const CloudModel model(model_pts, o.grid_cell_m);
  Cloud part;
  for (std::size_t i = 0; i < model_pts.size(); i += 3) part.push_back(model_pts[i]);
  EXPECT_EQ(fitness(part, model), 0.0);
  EXPECT_EQ(fitness(model_pts, model), 0.0);
  // Not symmetric: the model is not contained in the part.
  EXPECT_GT(fitness(model_pts, CloudModel(part, o.grid_cell_m)), 0.001);
  // A small misalignment is undone by ICP (no voxel grid: the points stay model points).
  LongTermReidOptions exact = o;
  exact.test_voxel_m = 0;
  exact.icp_max_iterations = 50;
  const Eigen::Isometry3f shift = Eigen::Translation3f(0.004f, -0.003f, 0.003f) *
                                  Eigen::AngleAxisf(0.01f, Eigen::Vector3f(0.2f, 1.0f, 0.1f).normalized());
  Cloud moved;
  for (const auto& p : part) moved.push_back(shift * p);
  const double before = fitness(moved, model);
  const MatchResult r = matchCloud(moved, model, exact);
  std::cout << "fitness of a contained cloud moved by 6 mm / 0.6 deg: " << before << " m before ICP, " << r.fitness
            << " m after " << r.iterations << " iterations\n";
  EXPECT_GT(before, 0.002);
  EXPECT_LT(r.fitness, 1e-4);
  const Eigen::Isometry3d back = r.transform * shift.cast<double>();
  EXPECT_LT(back.translation().norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(back.linear()).angle(), 1e-3);
  EXPECT_THROW(matchCloud(Cloud{}, model, o), Error);
}

struct Person {
  sim::BodyShape shape;
  StandardPose standard;
  CloudModel warped;    // model in the standard pose
  CloudModel rigid;     // model of the no-warp ablation (root frame)
};

// A model from three frames of a person (two bent poses, one at rest, three headings), as in 4.2.3:
// transformed clouds merged and voxel-gridded.
Person makePerson(const sim::BodyShape& shape, const LongTermReidOptions& o) {
  Person p;
  p.shape = shape;
  Cloud warped, rigid;
  const double headings[3] = {test::kPi, test::kPi + 0.7, test::kPi - 0.7};
  for (int f = 0; f < 3; ++f) {
    const auto angles = f == 0 ? test::standardAngles(o) : test::bentAngles(1.7 * f);
    const auto v = test::renderBody(shape, test::placed(angles, 2.4, 0.0, headings[f]));
    if (f == 0) p.standard = StandardPose::fromSkeleton(v.skeleton, o);
    const Cloud w = toStandardPose(v.points, segmentBody(v.points, v.skeleton, o), v.skeleton, p.standard, o);
    const Cloud r = toRootFrame(v.points, v.skeleton, o);
    warped.insert(warped.end(), w.begin(), w.end());
    rigid.insert(rigid.end(), r.begin(), r.end());
  }
  p.warped = CloudModel(voxelGrid(warped, o.model_voxel_m), o.grid_cell_m);
  p.rigid = CloudModel(voxelGrid(rigid, o.model_voxel_m), o.grid_cell_m);
  return p;
}

TEST(LongTermMatching, APersonMatchesTheirOwnModelBest) {
  const LongTermReidOptions o;
  std::vector<Person> people;
  std::mt19937 rng(11);
  for (int i = 0; i < 3; ++i) people.push_back(makePerson(sim::BodyShape::sample(rng), o));
  int warp_right = 0, rigid_right = 0;
  double own_sum = 0, other_sum = 0;
  for (std::size_t i = 0; i < people.size(); ++i) {
    // A test frame in another pose and heading; each person's test cloud is warped with the
    // person's own skeleton to every model's standard pose (the test skeleton's lengths are its own).
    const auto v = test::renderBody(people[i].shape, test::placed(test::bentAngles(0.6), 2.8, 0.2, test::kPi + 0.3));
    const auto labels = segmentBody(v.points, v.skeleton, o);
    const StandardPose own = StandardPose::fromSkeleton(v.skeleton, o);
    const Cloud test_warped = toStandardPose(v.points, labels, v.skeleton, own, o);
    const Cloud test_rigid = toRootFrame(v.points, v.skeleton, o);
    std::vector<CloudModel> warped_models, rigid_models;
    for (const auto& p : people) {
      warped_models.push_back(p.warped);
      rigid_models.push_back(p.rigid);
    }
    const auto fw = matchAll(test_warped, warped_models, o);
    const auto fr = matchAll(test_rigid, rigid_models, o);
    std::cout << "person " << i << ": fitness with the standard pose";
    for (double f : fw) std::cout << " " << f;
    std::cout << "; without";
    for (double f : fr) std::cout << " " << f;
    std::cout << "\n";
    warp_right += argmin(fw) == static_cast<int>(i) ? 1 : 0;
    rigid_right += argmin(fr) == static_cast<int>(i) ? 1 : 0;
    own_sum += fw[i];
    for (std::size_t j = 0; j < fw.size(); ++j) {
      if (j != i) other_sum += fw[j] / double(fw.size() - 1);
    }
    EXPECT_LT(fw[i], fr[i]);  // the standard pose fits the own model better than the rigid alignment
  }
  EXPECT_EQ(warp_right, 3);
  EXPECT_LT(own_sum, other_sum);
  (void)rigid_right;
}

}  // namespace
}  // namespace rgbd_people::reid
