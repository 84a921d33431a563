// Matching signatures (thesis 4.1.5, 4.1.7): the distance of two signatures and the gallery of
// training frames searched by nearest neighbour (thesis 4.1.8: single-frame classification).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rgbd_people/reid/options.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {

/// Distance between a probe and a gallery signature of the same method.
/// Per-joint methods: the probe is first passed through allJointsSubstitution when
/// options.matching == "aj"; the joints compared are those of signatureJoints(set,
/// no_hands_feet) that are valid in both and, for "tj", Tracked in the probe (eq. 4.3). L2: the
/// Euclidean distance of the concatenated rows (eq. 4.5); Hamming: the summed bit differences
/// (eq. 4.6). Baselines: see Metric. Returns +infinity when no joint can be compared; throws Error
/// when the methods or row sizes differ.
double signatureDistance(const Signature& probe, const Signature& gallery, const ReidOptions& options);

/// One gallery subject in a ranking.
struct SubjectMatch {
  int person = -1;          ///< subject id
  double distance = 0.0;    ///< distance to the subject's nearest gallery frame (+inf: none comparable)
  std::size_t index = 0;    ///< index of that frame in Gallery::signatures()
};

/// Training frames of the known subjects, searched by nearest neighbour. A kd-tree / LSH index
/// (OpenCV FLANN) is used where it pays (ReidOptions::search), with results equal to brute force up
/// to ties.
class Gallery {
 public:
  explicit Gallery(ReidOptions options = {});
  /// Adds a frame; `signature.person` (>= 0) is its subject. Throws Error for a signature of another
  /// method or row size, or a negative person.
  void add(Signature signature);
  std::size_t size() const { return signatures_.size(); }
  bool empty() const { return signatures_.empty(); }
  /// Subject ids in increasing order.
  std::vector<int> subjects() const;
  const std::vector<Signature>& signatures() const { return signatures_; }
  const ReidOptions& options() const { return options_; }
  /// Every subject once, by increasing distance (ties: lower id first); subjects with no comparable
  /// frame come last with +inf.
  std::vector<SubjectMatch> rank(const Signature& probe) const;

  /// Binary file (docs/reid.md, "Gallery files"): magic, version, options, signatures. save() writes
  /// through AtomicFile; load()/parse() throw Error("<file>: <problem>") for missing, truncated or
  /// corrupt files.
  void save(const std::string& path) const;
  static Gallery load(const std::string& path);
  static Gallery parse(const std::string& bytes, const std::string& source);

 private:
  ReidOptions options_;
  std::vector<Signature> signatures_;
  struct Index;
  mutable std::shared_ptr<Index> index_;  ///< built lazily by rank()
};

}  // namespace rgbd_people::reid
