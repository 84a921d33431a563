// Long-term re-identification (thesis 4.2.7; docs/reid-longterm.md): views reduced to clouds +
// skeletons, frames selected per sequence, body models of the gallery in the standard pose, every probe frame matched against all
// of them and classified by its skeleton lengths.
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/reid_longterm.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace rgbd_people::reid {

namespace {

void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("reid longterm", problem);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A selected frame, ready for the methods.
struct Prepared {
  int person = -1, sequence = -1;
  reid::Cloud standard;             // the standard pose (segmented points only)
  std::vector<int> labels;          // their links
  reid::Cloud root;                 // the same points in the root frame (no warp)
  reid::SkeletonDescriptor descriptor{};
  std::vector<double> face;         // the face descriptor (empty: no face found)
};

struct SequenceOut {
  std::vector<Prepared> frames;
  std::size_t views = 0;
  std::vector<std::string> rejected;  // reasons
  std::vector<double> seg_ms, warp_ms, filter_ms;
};

// Bone lengths of a skeleton (the Nite15 bones, Kinect20 converted).
std::vector<double> boneLengths(const Skeleton& s) {
  const Skeleton n = s.jointSet() == JointSet::Nite15 ? s : s.toJointSet(JointSet::Nite15);
  std::vector<double> out;
  for (const auto& [a, b] : Skeleton::bones(JointSet::Nite15))
    out.push_back((n[std::size_t(b)].position - n[std::size_t(a)].position).norm());
  return out;
}

// Selection, standard pose (the selected frame nearest the sequence's median bones, with the median
// lengths) and the
// per-frame transformation of one sequence's samples (in order).
SequenceOut prepareSequence(const std::vector<const LongTermSample*>& samples, const FrameSelectionOptions& selection,
                            const LongTermReidOptions& lo) {
  SequenceOut out;
  out.views = samples.size();
  std::vector<Skeleton> skeletons;
  std::vector<reid::FaceCheck> faces;
  for (const LongTermSample* s : samples) {
    skeletons.push_back(s->skeleton);
    faces.push_back(s->face_check);
  }
  const std::vector<reid::FrameVerdict> verdicts = reid::selectFrames(skeletons, selection, faces);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (verdicts[i].ok && samples[i]->points.size() >= 50) {
      kept.push_back(i);
    } else {
      out.rejected.push_back(verdicts[i].ok ? "too few points" : verdicts[i].reason);
    }
  }
  if (kept.empty()) return out;
  // The reference frame: bones nearest (relative L1) to the medians of the kept frames.
  std::vector<std::vector<double>> lengths;
  for (std::size_t i : kept) lengths.push_back(boneLengths(skeletons[i]));
  std::vector<double> med(lengths.front().size());
  for (std::size_t b = 0; b < med.size(); ++b) {
    std::vector<double> v;
    for (const auto& l : lengths) v.push_back(l[b]);
    med[b] = median(v);
  }
  std::size_t ref = 0;
  double best = 1e300;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    double d = 0;
    for (std::size_t b = 0; b < med.size(); ++b) d += std::abs(lengths[k][b] - med[b]) / std::max(med[b], 1e-3);
    if (d < best) best = d, ref = k;
  }
  // The reference with its torso joints and limb bones at their medians over the kept frames (directions its
  // own): one frame's bones carry the tracker's noise (4-8 cm at the hands and feet), and the
  // gallery's and the probe's standard poses would differ by as much.
  Skeleton reference = skeletons[kept[ref]];
  try {
    const JointSet set = reference.jointSet();
    const std::size_t root = std::size_t(reid::rootJoint(set));
    // Torso joints: their median place in each kept frame's root frame (the tracker's jitter of the
    // root orientation, 5-10 degrees, would otherwise move the shoulders of the reference by 5 cm).
    std::vector<bool> torso(reference.size(), false);
    for (const reid::BodyLink& l : reid::bodyLinks(set))
      if (l.torso) torso[std::size_t(l.parent)] = torso[std::size_t(l.child)] = true;
    std::vector<Skeleton> oriented;
    for (std::size_t i : kept) oriented.push_back(reid::withLinkOrientations(skeletons[i], lo));
    const Skeleton ref_o = reid::withLinkOrientations(reference, lo);
    const Eigen::Quaterniond q_ref = *ref_o[root].orientation;
    const Eigen::Vector3d t_ref = ref_o[root].position;
    for (std::size_t j = 0; j < reference.size(); ++j) {
      if (!torso[j] || j == root) continue;
      std::vector<double> c[3];
      for (const Skeleton& o : oriented) {
        const Eigen::Vector3d v = o[root].orientation->inverse() * (o[j].position - o[root].position);
        for (int a = 0; a < 3; ++a) c[a].push_back(v[a]);
      }
      reference[j].position = t_ref + q_ref * Eigen::Vector3d(median(c[0]), median(c[1]), median(c[2]));
    }
    // Limb bones: the median length, in the reference's direction, chained from the torso.
    const auto& bones = Skeleton::bones(set);
    std::vector<std::vector<double>> len(bones.size());
    for (std::size_t i : kept)
      for (std::size_t b = 0; b < bones.size(); ++b)
        len[b].push_back((skeletons[i][std::size_t(bones[b].second)].position -
                          skeletons[i][std::size_t(bones[b].first)].position).norm());
    const Skeleton orig = skeletons[kept[ref]];
    std::vector<bool> done = torso;
    done[root] = true;
    for (std::size_t pass = 0; pass < bones.size(); ++pass) {
      bool changed = false;
      for (std::size_t b = 0; b < bones.size(); ++b) {
        const auto [pa, ch] = bones[b];
        if (!done[std::size_t(pa)] || done[std::size_t(ch)]) continue;
        const Eigen::Vector3d d = orig[std::size_t(ch)].position - orig[std::size_t(pa)].position;
        reference[std::size_t(ch)].position =
            reference[std::size_t(pa)].position + (d.norm() > 1e-9 ? d.normalized() * median(len[b]) : d);
        done[std::size_t(ch)] = changed = true;
      }
      if (!changed) break;
    }
  } catch (const Error& e) {
    out.rejected.assign(samples.size(), std::string("no standard pose: ") + e.what());
    return out;
  }
  reid::StandardPose pose;
  try {
    pose = reid::StandardPose::fromSkeleton(reid::withLinkOrientations(reference, lo), lo);
  } catch (const Error& e) {
    out.rejected.assign(samples.size(), std::string("no standard pose: ") + e.what());
    return out;
  }
  for (std::size_t i : kept) {
    const LongTermSample& s = *samples[i];
    try {
    Prepared p;
    p.person = s.person;
    p.sequence = s.sequence;
    const Skeleton sk = reid::withLinkOrientations(s.skeleton, lo);
    auto t0 = std::chrono::steady_clock::now();
    const std::vector<int> labels = reid::segmentBody(s.points, sk, lo);
    out.seg_ms.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();
    p.standard = reid::toStandardPose(s.points, labels, sk, pose, lo, &p.labels);
    out.warp_ms.push_back(msSince(t0));
    t0 = std::chrono::steady_clock::now();
    // "Filtering": the voxel grid of the test cloud, what matchAll does before the ICP.
    const reid::Cloud filtered = reid::voxelGrid(p.standard, lo.test_voxel_m);
    out.filter_ms.push_back(msSince(t0));
    reid::Cloud labelled;
    for (std::size_t k = 0; k < s.points.size(); ++k)
      if (labels[k] >= 0) labelled.push_back(s.points[k]);
    p.root = reid::toRootFrame(labelled, sk, lo);
    if (p.standard.size() < 50 || filtered.empty()) {
      out.rejected.push_back("too few segmented points");
      continue;
    }
    p.descriptor = reid::skeletonDescriptor(s.skeleton, s.up, s.offset);
    p.face = s.face;
    out.frames.push_back(std::move(p));
    } catch (const Error& e) {
      out.rejected.push_back(std::string("transformation failed: ") + e.what());
    }
  }
  return out;
}

// The first words of a rejection reason (the kind, without the numbers).
std::string reasonKind(const std::string& r) {
  const std::size_t cut = r.find_first_of("(0123456789");
  std::string k = r.substr(0, cut);
  while (!k.empty() && (k.back() == ' ' || k.back() == ',')) k.pop_back();
  if (k.rfind("bone ", 0) == 0 && r.find("median") != std::string::npos) return "bone off the sequence's median";
  if (k.rfind("bone ", 0) == 0) return "bone outside the human range";
  if (k.rfind("no standard pose", 0) == 0) return "no standard pose";
  if (k.rfind("transformation failed", 0) == 0) return "transformation failed";
  return k;
}

// Models of one subject from its frames (indices into `frames`).
struct SubjectModels {
  reid::CloudModel warped, rigid;
  std::size_t points = 0;
};

// At most max_frames of `frames` (0: all), evenly spaced.
std::vector<const Prepared*> evenlySpaced(const std::vector<const Prepared*>& frames, int max_frames) {
  if (max_frames <= 0 || int(frames.size()) <= max_frames) return frames;
  std::vector<const Prepared*> even;
  for (int k = 0; k < max_frames; ++k) even.push_back(frames[std::size_t(k) * frames.size() / std::size_t(max_frames)]);
  return even;
}

// The standard-pose body model of one subject's frames.
reid::BodyModel warpedModel(const std::vector<const Prepared*>& use, JointSet set, const LongTermReidOptions& lo) {
  reid::BodyModelBuilder warped(set, lo);
  for (const Prepared* p : use) warped.add(p->standard, p->labels);
  return warped.model();
}

SubjectModels buildModels(const std::vector<const Prepared*>& frames, JointSet set, int max_frames,
                          const LongTermReidOptions& lo, bool need_rigid) {
  const std::vector<const Prepared*> use = evenlySpaced(frames, max_frames);
  SubjectModels m;
  reid::Cloud wp = warpedModel(use, set, lo).points;
  m.points = wp.size();
  m.warped = reid::CloudModel(std::move(wp), lo.grid_cell_m);
  if (need_rigid) {
    LongTermReidOptions rigid = lo;
    rigid.model_part_icp_iterations = 0;  // no parts to register without the warp
    reid::BodyModelBuilder b(set, rigid);
    for (const Prepared* p : use) b.add(p->root, p->labels);
    m.rigid = reid::CloudModel(b.finish(), lo.grid_cell_m);
  }
  return m;
}

std::unique_ptr<reid::SkeletonClassifier> makeClassifier(const std::string& kind,
                                                         const std::vector<reid::SkeletonDescriptor>& x,
                                                         const std::vector<int>& y, const LongTermReidOptions& lo) {
  if (kind == "nn") return std::make_unique<reid::SkeletonNearestNeighbour>(x, y);
  if (kind == "svm") return std::make_unique<reid::SkeletonOneVsAllSvm>(x, y, lo);
  return std::make_unique<reid::SkeletonGenericSvm>(x, y, lo);
}

// Distances of one probe per method, in the order of `subjects`.
struct ProbeScores {
  std::vector<std::vector<double>> per_method;
  double match_ms = 0;
};

eval::ReidProbe rankOf(const std::vector<double>& d, const std::vector<int>& subjects, int truth, int sequence) {
  std::vector<std::size_t> order(d.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] < d[b]; });
  eval::ReidProbe p;
  p.truth = truth;
  p.sequence = sequence;
  for (std::size_t i : order) {
    p.ranking.push_back(subjects[i]);
    p.distances.push_back(d[i]);
  }
  return p;
}

// One evaluation: models from `train`, every frame of `test` ranked. Returns per-method probes.
struct EvalOut {
  std::vector<std::vector<eval::ReidProbe>> probes;  // [method]
  std::vector<double> match_ms, pcm_ms;
  double model_points = 0;
  std::size_t train_frames = 0, face_train_frames = 0;
};

bool isFaceMethod(const std::string& m) { return m == "face" || m == "face+skeleton"; }

// The face methods' one-vs-all SVMs (face, face + skeleton concatenated) on the training frames
// with a face; empty when fewer than two subjects have one.
struct FaceClassifiers {
  std::unique_ptr<reid::OneVsAllSvm> face, both;
  std::size_t frames = 0;
  // Distances in the order of `subjects`: a subject without a training face ranks last.
  std::vector<double> distances(const reid::OneVsAllSvm& svm, const std::vector<double>& row,
                                const std::vector<int>& subjects) const {
    const std::vector<double> d = svm.distances(row);
    std::vector<double> out(subjects.size(), 1e300);
    for (std::size_t i = 0; i < svm.subjects().size(); ++i) {
      const auto it = std::lower_bound(subjects.begin(), subjects.end(), svm.subjects()[i]);
      if (it != subjects.end() && *it == svm.subjects()[i]) out[std::size_t(it - subjects.begin())] = d[i];
    }
    return out;
  }
};

std::vector<double> faceAndSkeleton(const Prepared& p) {
  std::vector<double> row = p.face;
  row.insert(row.end(), p.descriptor.begin(), p.descriptor.end());
  return row;
}

FaceClassifiers trainFaces(const std::vector<const Prepared*>& train, bool face, bool both, const LongTermReidOptions& lo) {
  FaceClassifiers c;
  std::vector<std::vector<double>> rows_face, rows_both;
  std::vector<int> y;
  for (const Prepared* p : train) {
    if (p->face.empty()) continue;
    if (face) rows_face.push_back(p->face);
    if (both) rows_both.push_back(faceAndSkeleton(*p));
    y.push_back(p->person);
  }
  c.frames = y.size();
  if (std::set<int>(y.begin(), y.end()).size() < 2) return c;
  if (face) c.face = std::make_unique<reid::OneVsAllSvm>(rows_face, y, lo);
  if (both) c.both = std::make_unique<reid::OneVsAllSvm>(rows_both, y, lo);
  return c;
}

EvalOut evaluate(const std::vector<const Prepared*>& train, const std::vector<const Prepared*>& test,
                 const std::vector<int>& subjects, JointSet set, const LongTermScoreOptions& so,
                 const LongTermReidOptions& lo) {
  const auto& methods = so.methods;
  auto has = [&](const std::string& m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  const bool need_pcm = has("pcm") || has("pcm+skeleton");
  const bool need_rigid = has("pcm-no-warp");
  const bool need_skel = has("skeleton") || has("pcm+skeleton");
  const FaceClassifiers faces = trainFaces(train, has("face"), has("face+skeleton"), lo);
  EvalOut out;
  out.train_frames = train.size();
  out.face_train_frames = faces.frames;
  // Models per subject (in parallel).
  std::vector<SubjectModels> models(subjects.size());
  if (need_pcm || need_rigid) {
    parallelFor(subjects.size(), so.jobs, [&](std::size_t i) {
      std::vector<const Prepared*> mine;
      for (const Prepared* p : train)
        if (p->person == subjects[i]) mine.push_back(p);
      models[i] = buildModels(mine, set, so.model_frames, lo, need_rigid);
    });
    for (const auto& m : models) out.model_points += double(m.points) / double(models.size());
  }
  std::vector<reid::CloudModel> warped, rigid;
  for (auto& m : models) {
    warped.push_back(std::move(m.warped));
    rigid.push_back(std::move(m.rigid));
  }
  std::unique_ptr<reid::SkeletonClassifier> classifier;
  if (need_skel) {
    std::vector<reid::SkeletonDescriptor> x;
    std::vector<int> y;
    for (const Prepared* p : train) {
      x.push_back(p->descriptor);
      y.push_back(p->person);
    }
    classifier = makeClassifier(so.skeleton_classifier, x, y, lo);
    require(classifier->subjects() == subjects, "the skeleton classifier's subjects differ from the models'");
  }
  std::vector<ProbeScores> scores(test.size());
  std::vector<double> pcm_ms(test.size(), 0.0);
  parallelFor(test.size(), so.jobs, [&](std::size_t i) {
    const Prepared& p = *test[i];
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> f_pcm, f_rigid, d_skel;
    if (need_pcm) {
      f_pcm = reid::matchAll(p.standard, warped, lo, std::size_t(so.refine_best));
      pcm_ms[i] = msSince(t0);
    }
    if (need_rigid) f_rigid = reid::matchAll(p.root, rigid, lo, std::size_t(so.refine_best));
    if (need_skel) d_skel = classifier->distances(p.descriptor);
    ProbeScores& s = scores[i];
    for (const std::string& m : methods) {
      if (m == "pcm") s.per_method.push_back(f_pcm);
      else if (m == "pcm-no-warp") s.per_method.push_back(f_rigid);
      else if (m == "skeleton") s.per_method.push_back(d_skel);
      else if (m == "face") s.per_method.push_back(faces.face && !p.face.empty() ? faces.distances(*faces.face, p.face, subjects) : std::vector<double>{});
      else if (m == "face+skeleton")
        s.per_method.push_back(faces.both && !p.face.empty() ? faces.distances(*faces.both, faceAndSkeleton(p), subjects) : std::vector<double>{});
      else {
        // Eq. 4.11 multiplies the two; the SVMs' distances (minus decision values) are shifted to be
        // positive first so that the product keeps its order (the NN distances already are).
        std::vector<double> d = d_skel;
        if (so.skeleton_classifier != "nn") {
          const double lo_d = *std::min_element(d.begin(), d.end());
          for (double& v : d) v = v - lo_d + 1e-3;
        }
        s.per_method.push_back(reid::combineDistances(f_pcm, d));
      }
    }
    s.match_ms = msSince(t0);
  });
  out.probes.resize(methods.size());
  for (std::size_t i = 0; i < test.size(); ++i) {
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (isFaceMethod(methods[m]) && scores[i].per_method[m].empty()) continue;  // no face: not a face probe
      out.probes[m].push_back(rankOf(scores[i].per_method[m], subjects, test[i]->person, test[i]->sequence));
    }
    out.match_ms.push_back(scores[i].match_ms);
    if (need_pcm) out.pcm_ms.push_back(pcm_ms[i]);
  }
  return out;
}

// Sequences of samples, in the samples' order.
std::vector<std::vector<const LongTermSample*>> bySequence(const std::vector<LongTermSample>& samples) {
  std::map<std::pair<int, int>, std::size_t> index;
  std::vector<std::vector<const LongTermSample*>> out;
  for (const LongTermSample& s : samples) {
    const auto key = std::make_pair(s.person, s.sequence);
    auto it = index.find(key);
    if (it == index.end()) it = index.emplace(key, out.size()).first, out.emplace_back();
    out[it->second].push_back(&s);
  }
  return out;
}

}  // namespace

const std::vector<std::string>& longTermMethods() {
  static const std::vector<std::string> m{"pcm", "pcm-no-warp", "skeleton", "pcm+skeleton", "face", "face+skeleton"};
  return m;
}

bool isLongTermMethod(const std::string& method) {
  const auto& m = longTermMethods();
  return std::find(m.begin(), m.end(), method) != m.end();
}

double LongTermTimings::fps() const {
  const double total = segmentation_ms + transformation_ms + filtering_ms + matching_ms;
  return total > 0 ? 1000.0 / total : 0.0;
}

void LongTermScoreOptions::validate() const {
  require(!methods.empty(), "no method given");
  std::set<std::string> seen;
  for (const std::string& m : methods) {
    std::string list;
    for (const std::string& n : longTermMethods()) list += (list.empty() ? "" : ", ") + n;
    require(isLongTermMethod(m), "unknown method '" + m + "' (long-term methods: " + list + ")");
    require(seen.insert(m).second, "method '" + m + "' given twice");
  }
  require(skeleton_classifier == "nn" || skeleton_classifier == "svm" || skeleton_classifier == "generic",
          "skeleton classifier must be nn, svm or generic (got '" + skeleton_classifier + "')");
  require(folds >= 0 && folds <= 20, "folds must lie in [0, 20]");
  require(model_frames >= 0, "model frames must be >= 0 (0 = all)");
  require(refine_best >= 0, "refine best must be >= 0 (0 = all)");
  require(jobs >= 1 && jobs <= 64, "jobs must lie in [1, 64]");
}

LongTermSample longTermSample(const reid::PersonView& view, double voxel, reid::FaceFinder* faces) {
  const Frame& f = view.frame;
  require(f.sensor_pose.has_value(), "frame " + std::to_string(f.index) + " has no sensor pose (needed for the ground plane)");
  require(!view.mask.empty() && view.mask.size() == f.depth.size() && view.mask.type() == CV_8U,
          "the mask must be CV_8U of the depth image's size");
  LongTermSample s;
  s.person = view.person;
  s.sequence = view.sequence;
  s.skeleton = view.skeleton;
  reid::Cloud pts;
  for (int r = 0; r < view.mask.rows; ++r) {
    const std::uint8_t* m = view.mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < view.mask.cols; ++c) {
      if (!m[c]) continue;
      const Eigen::Vector3f p = f.pointAt(c, r);
      if (p.allFinite() && p.z() > 0) pts.push_back(p);
    }
  }
  s.points = voxel > 0 ? reid::voxelGrid(pts, voxel) : std::move(pts);
  // height of a camera point p = (T_world_camera p).z = R.row(2) p + t.z
  const Pose& T = *f.sensor_pose;
  s.up = T.linear().row(2).transpose();
  s.offset = T.translation().z();
  const Skeleton& sk = view.skeleton;
  const Eigen::Vector3d head = sk.jointSet() == JointSet::Kinect20 ? sk[KinectJoint::Head].position : sk[NiteJoint::Head].position;
  if (faces && !f.color.empty() && f.color.type() == CV_8UC3 && f.color_intrinsics.valid() && head.allFinite()) {
    // Clipped to the image (the box is rounded back from the scaled search window).
    const cv::Rect box = faces->find(f.color, f.color_intrinsics, head) & cv::Rect(0, 0, f.color.cols, f.color.rows);
    const bool found = box.width >= 8 && box.height >= 8;
    s.face_check = found ? reid::FaceCheck::Found : reid::FaceCheck::Missing;
    if (found) s.face = reid::faceDescriptor(f.color, box);
  }
  return s;
}

LongTermResult scoreLongTerm(const std::vector<LongTermSample>& gallery, const std::vector<LongTermSample>& probes,
                             const LongTermScoreOptions& so, const Config& config) {
  so.validate();
  const LongTermReidOptions& lo = config.reid_longterm;
  lo.validate();
  config.reid_frames.validate();
  auto log = [&](const std::string& l) {
    if (so.log) so.log(l);
  };
  LongTermResult result;
  result.gallery_views = gallery.size();
  result.probe_views = probes.size();
  require(!gallery.empty(), "no gallery view");
  const JointSet set = gallery.front().skeleton.jointSet();
  for (const auto* list : {&gallery, &probes})
    for (const LongTermSample& s : *list)
      require(s.skeleton.jointSet() == set, "gallery and probe skeletons must share one joint set");

  // Selection and transformation per sequence.
  const auto gseq = bySequence(gallery), pseq = bySequence(probes);
  std::vector<SequenceOut> gout(gseq.size()), pout(pseq.size());
  parallelFor(gseq.size() + pseq.size(), so.jobs, [&](std::size_t i) {
    if (i < gseq.size()) gout[i] = prepareSequence(gseq[i], config.reid_frames, lo);
    else pout[i - gseq.size()] = prepareSequence(pseq[i - gseq.size()], config.reid_frames, lo);
  });
  std::vector<double> seg, warp, filt;
  for (auto* outs : {&gout, &pout}) {
    for (const SequenceOut& o : *outs) {
      for (const std::string& r : o.rejected) ++result.rejected[reasonKind(r)];
      seg.insert(seg.end(), o.seg_ms.begin(), o.seg_ms.end());
      warp.insert(warp.end(), o.warp_ms.begin(), o.warp_ms.end());
      filt.insert(filt.end(), o.filter_ms.begin(), o.filter_ms.end());
    }
  }
  std::vector<const Prepared*> train, test;
  std::vector<std::vector<const Prepared*>> train_seqs;
  for (const SequenceOut& o : gout) {
    train_seqs.emplace_back();
    for (const Prepared& p : o.frames) train.push_back(&p), train_seqs.back().push_back(&p);
  }
  std::set<int> subject_set;
  for (const Prepared* p : train) subject_set.insert(p->person);
  if (subject_set.empty()) {
    // Say why, the most frequent reasons first, and how to use Kinect frames without faces.
    std::map<std::string, std::size_t> why;
    for (const SequenceOut& o : gout)
      for (const std::string& r : o.rejected) ++why[reasonKind(r)];
    std::vector<std::pair<std::size_t, std::string>> order;
    for (const auto& [k, n] : why) order.emplace_back(n, k);
    std::sort(order.rbegin(), order.rend());
    std::string list;
    for (std::size_t i = 0; i < order.size() && i < 3; ++i)
      list += (list.empty() ? "" : ", ") + order[i].second + " " + std::to_string(order[i].first);
    std::string hint;
    if (why.count("no face near the head joint"))
      hint = "; Kinect frames without a face found: --set reid_frames.kinect_view_check=pose selects them by the pose";
    require(false, "no gallery frame survives the frame selection (" + std::to_string(gallery.size()) + " views; rejected: " +
                       list + ")" + hint);
  }
  const std::vector<int> subjects(subject_set.begin(), subject_set.end());
  std::size_t unknown = 0;
  std::set<int> probe_subjects;
  for (const SequenceOut& o : pout) {
    for (const Prepared& p : o.frames) {
      if (!subject_set.count(p.person)) {
        ++unknown;
        continue;
      }
      test.push_back(&p);
      probe_subjects.insert(p.person);
    }
  }
  if (unknown) log(std::to_string(unknown) + " probe frames of subjects without a gallery frame left out");
  result.gallery_selected = train.size();
  result.probe_selected = test.size();
  result.gallery_subjects = subjects.size();
  result.probe_subjects = probe_subjects.size();
  log("frames selected: gallery " + std::to_string(train.size()) + " of " + std::to_string(gallery.size()) +
      ", probe " + std::to_string(test.size()) + " of " + std::to_string(probes.size()));

  result.methods.resize(so.methods.size());
  for (std::size_t m = 0; m < so.methods.size(); ++m) result.methods[m].method = so.methods[m];

  // Cross validation on the gallery: fold k of every sequence held out.
  if (so.folds >= 2) {
    std::vector<std::vector<eval::ReidProbe>> cv(so.methods.size());
    for (int k = 0; k < so.folds; ++k) {
      std::vector<const Prepared*> tr, te;
      for (const auto& seq : train_seqs) {
        const std::size_t n = seq.size();
        for (std::size_t i = 0; i < n; ++i) {
          const bool held = i * std::size_t(so.folds) / std::max<std::size_t>(n, 1) == std::size_t(k);
          (held ? te : tr).push_back(seq[i]);
        }
      }
      // Every subject needs a training frame in this fold.
      std::set<int> have;
      for (const Prepared* p : tr) have.insert(p->person);
      std::vector<const Prepared*> te_known;
      for (const Prepared* p : te)
        if (have.count(p->person)) te_known.push_back(p);
      const std::vector<int> fold_subjects(have.begin(), have.end());
      if (fold_subjects.size() < 2 || te_known.empty()) continue;
      EvalOut e = evaluate(tr, te_known, fold_subjects, set, so, lo);
      for (std::size_t m = 0; m < so.methods.size(); ++m)
        for (auto& p : e.probes[m]) {
          // Rankings over the fold's subjects; the subjects missing in the fold rank last.
          for (int s : subjects)
            if (!have.count(s)) p.ranking.push_back(s), p.distances.push_back(1e300);
          cv[m].push_back(std::move(p));
        }
      log("cross validation fold " + std::to_string(k + 1) + "/" + std::to_string(so.folds) + ": " +
          std::to_string(te_known.size()) + " frames");
    }
    for (std::size_t m = 0; m < so.methods.size(); ++m) {
      if (cv[m].empty()) continue;
      result.methods[m].has_cv = true;
      result.methods[m].cv = eval::scoreReid(cv[m], subjects);
    }
  }

  if (!test.empty()) {
    EvalOut e = evaluate(train, test, subjects, set, so, lo);
    result.model_points = e.model_points;
    for (std::size_t m = 0; m < so.methods.size(); ++m) {
      LongTermMethodResult& r = result.methods[m];
      r.test = eval::scoreReid(e.probes[m], subjects);
      r.gallery_frames = isFaceMethod(r.method) ? e.face_train_frames : train.size();
      r.probe_frames = e.probes[m].size();
      r.match_ms = median(e.match_ms);
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s: test rank-1 %.1f %%, nAUC %.1f %%, R1 multi %.1f %%", r.method.c_str(),
                    100 * r.test.rank1, 100 * r.test.nauc, 100 * r.test.rank1_multi);
      log(buf);
    }
    result.timings.matching_ms = median(e.pcm_ms);
  }
  result.timings.segmentation_ms = median(seg);
  result.timings.transformation_ms = median(warp);
  result.timings.filtering_ms = median(filt);
  result.timings.models = subjects.size();
  return result;
}

std::map<int, reid::BodyModel> buildBodyModels(const std::vector<LongTermSample>& samples,
                                               const LongTermScoreOptions& so, const Config& config) {
  so.validate();
  const LongTermReidOptions& lo = config.reid_longterm;
  lo.validate();
  config.reid_frames.validate();
  require(!samples.empty(), "no view to build body models from");
  const JointSet set = samples.front().skeleton.jointSet();
  for (const LongTermSample& s : samples) require(s.skeleton.jointSet() == set, "the skeletons must share one joint set");
  const auto seqs = bySequence(samples);
  std::vector<SequenceOut> outs(seqs.size());
  parallelFor(seqs.size(), so.jobs, [&](std::size_t i) { outs[i] = prepareSequence(seqs[i], config.reid_frames, lo); });
  std::map<int, std::vector<const Prepared*>> frames;
  for (const SequenceOut& o : outs)
    for (const Prepared& p : o.frames) frames[p.person].push_back(&p);
  require(!frames.empty(), "no frame survives the frame selection");
  std::vector<int> subjects;
  for (const auto& [person, f] : frames) subjects.push_back(person);
  std::vector<reid::BodyModel> models(subjects.size());
  parallelFor(subjects.size(), so.jobs, [&](std::size_t i) {
    models[i] = warpedModel(evenlySpaced(frames.at(subjects[i]), so.model_frames), set, lo);
  });
  std::map<int, reid::BodyModel> out;
  for (std::size_t i = 0; i < subjects.size(); ++i) out[subjects[i]] = std::move(models[i]);
  return out;
}

}  // namespace rgbd_people::reid
