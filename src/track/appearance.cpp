// The colour appearance term of the tracker (thesis 3.5, 3.9.3).
#include "rgbd_people/track/appearance.h"

#include <unordered_map>

#include "rgbd_people/core/error.h"
#include "rgbd_people/track/color_classifier.h"

namespace rgbd_people::track {

namespace {

class ColorAppearance final : public AppearanceTerm {
 public:
  enum class Mode { Online, Fixed, Bhattacharyya };

  ColorAppearance(Mode mode, const ColorClassifierOptions& options, std::uint64_t seed)
      : mode_(mode), options_(options), seed_(seed), space_(options.color_space) {
    options.validate();
  }

  std::string name() const override {
    switch (mode_) {
      case Mode::Online: return "online-color";
      case Mode::Fixed: return "fixed-color";
      case Mode::Bhattacharyya: return "bhattacharyya-color";
    }
    return "color";
  }

  void beginFrame(const std::vector<Detection>& detections) override {
    hists_.clear();
    hists_.reserve(detections.size());
    for (const Detection& d : detections)
      hists_.push_back(ColorHistogram::fromBgr(d.colors, space_, options_.bins, options_.max_samples));
  }

  double cost(int track_id, std::size_t detection) const override {
    const auto it = models_.find(track_id);
    if (it == models_.end() || detection >= hists_.size() || hists_[detection].empty()) return 0.0;
    const Model& m = it->second;
    if (mode_ == Mode::Bhattacharyya) {
      if (m.last.empty()) return 0.0;
      return 2.0 * bhattacharyyaDistance(m.last, hists_[detection]) - 1.0;
    }
    return -m.classifier.confidence(hists_[detection]);
  }

  void addTrack(int track_id, std::size_t detection) override {
    Model m{OnlineColorClassifier(options_, seed_ * 0x9E3779B97F4A7C15ull + std::uint64_t(track_id)), {}};
    models_.erase(track_id);
    auto it = models_.emplace(track_id, std::move(m)).first;
    std::vector<std::size_t> others;
    for (std::size_t k = 0; k < hists_.size(); ++k)
      if (k != detection) others.push_back(k);
    train(it->second, detection, others, true);
  }

  void learn(int track_id, std::size_t detection, const std::vector<std::size_t>& others) override {
    const auto it = models_.find(track_id);
    if (it == models_.end()) return;
    train(it->second, detection, others, false);
  }

  void removeTrack(int track_id) override { models_.erase(track_id); }

 private:
  struct Model {
    OnlineColorClassifier classifier;
    ColorHistogram last;  // the histogram of the last associated detection (Bhattacharyya mode)
  };

  void train(Model& m, std::size_t detection, const std::vector<std::size_t>& others, bool first) {
    if (detection >= hists_.size() || hists_[detection].empty()) return;
    if (mode_ == Mode::Bhattacharyya) {
      m.last = hists_[detection];
      return;
    }
    // Fixed mode: trained until the first update that actually learnt something, then frozen.
    if (mode_ == Mode::Fixed && !first && m.classifier.updates() > 0) return;
    std::vector<const ColorHistogram*> negatives;
    for (std::size_t k : others)
      if (k < hists_.size() && !hists_[k].empty()) negatives.push_back(&hists_[k]);
    m.classifier.update(hists_[detection], negatives);
  }

  Mode mode_;
  ColorClassifierOptions options_;
  std::uint64_t seed_;
  ColorSpace space_;
  std::vector<ColorHistogram> hists_;
  std::unordered_map<int, Model> models_;
};

}  // namespace

std::unique_ptr<AppearanceTerm> makeColorAppearance(AppearanceMode mode, const ColorClassifierOptions& options,
                                                    std::uint64_t seed) {
  if (mode == AppearanceMode::Online) return std::make_unique<ColorAppearance>(ColorAppearance::Mode::Online, options, seed);
  if (mode == AppearanceMode::Fixed) return std::make_unique<ColorAppearance>(ColorAppearance::Mode::Fixed, options, seed);
  if (mode == AppearanceMode::Bhattacharyya)
    return std::make_unique<ColorAppearance>(ColorAppearance::Mode::Bhattacharyya, options, seed);
  throw Error("tracker", std::string("appearance: must be online, fixed or bhattacharyya for a colour term (got '") +
                             enumName(mode) + "')");
}

}  // namespace rgbd_people::track
