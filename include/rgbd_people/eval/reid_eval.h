// Re-identification scores as the thesis computes them (4.1.9): Cumulative Matching Characteristic
// (CMC), rank-1 and normalized area under the CMC (nAUC), each per subject and then averaged over
// subjects, plus the multi-frame rank-1 of sequence-wise voting (4.1.8). docs/evaluation.md,
// "Re-identification metrics".
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rgbd_people::eval {

/// The ranking of one probe frame against the gallery.
struct ReidProbe {
  int truth = -1;                 ///< the probe's true subject
  int sequence = -1;              ///< probe sequence (unit of voting); frames of one sequence share it
  std::vector<int> ranking;       ///< gallery subjects, best first (every subject once)
  std::vector<double> distances;  ///< the distance of each ranked subject (same order)
};

struct ReidScores {
  /// cmc[k-1]: share of probe frames whose truth is among the k best subjects, averaged over
  /// subjects (k = 1 .. number of gallery subjects).
  std::vector<double> cmc;
  double rank1 = 0.0;        ///< cmc[0]
  double nauc = 0.0;         ///< (1/N) sum_k cmc[k-1], N = gallery subjects (1.0 = perfect)
  double rank1_multi = 0.0;  ///< share of sequences whose vote is right, averaged over subjects
  std::size_t probes = 0;    ///< probe frames scored
  std::size_t sequences = 0;
  std::map<int, double> rank1_per_subject;        ///< single-frame rank-1 of each probe subject
  std::map<int, double> rank1_multi_per_subject;  ///< share of each subject's sequences voted right
  /// Mean rank (1-based) of the truth for each probe subject.
  std::map<int, double> mean_rank_per_subject;
};

/// Scores probe rankings against a gallery of `gallery_subjects`. A probe whose truth is not a
/// gallery subject throws Error; probes with an empty ranking count as wrong at every rank.
ReidScores scoreReid(const std::vector<ReidProbe>& probes, const std::vector<int>& gallery_subjects);

/// Multi-frame voting (thesis 4.1.8): the subject ranked first by most frames; ties go to the
/// subject with the smaller summed rank-1 distance, then to the lower id. -1 for no frames.
int voteSequence(const std::vector<const ReidProbe*>& frames);

/// CMC curves as a PNG plot (recognition rate vs rank), one line per (label, cmc).
void writeCmcPlot(const std::string& path, const std::vector<std::pair<std::string, std::vector<double>>>& curves,
                  const std::string& title);

}  // namespace rgbd_people::eval
