// Sequence descriptors, clip classifiers (nearest neighbour, one-vs-rest SVM), protocols and
// confusion matrices (thesis 5.4, 5.5). docs/actions.md.
#include "rgbd_people/action/sequence.h"

#include "rgbd_people/action/skeleton_descriptor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/atomic_file.h"

namespace rgbd_people::action {
namespace {

/// Centres the columns and divides every column by one common factor, the RMS standard deviation of
/// the columns (so the mean feature variance is 1 and RBF's gamma = 1 / D is on the right scale).
/// One factor for all columns keeps the relative scale of PCA components (per-column scaling would
/// whiten them and blow up the noise directions).
struct Standardizer {
  cv::Mat mean;  // 1 x D, CV_32F
  double inv_scale = 1.0;
  void fit(const cv::Mat& rows) {
    cv::reduce(rows, mean, 0, cv::REDUCE_AVG, CV_32F);
    double sum_var = 0;
    for (int c = 0; c < rows.cols; ++c) {
      cv::Scalar mu, sd;
      cv::meanStdDev(rows.col(c), mu, sd);
      sum_var += sd[0] * sd[0];
    }
    const double rms = std::sqrt(sum_var / std::max(1, rows.cols));
    inv_scale = rms > 1e-12 ? 1.0 / rms : 1.0;
  }
  bool empty() const { return mean.empty(); }
  cv::Mat apply(const cv::Mat& rows) const {
    if (empty()) return rows;
    cv::Mat out(rows.size(), CV_32F);
    for (int r = 0; r < rows.rows; ++r) {
      cv::Mat o = out.row(r);
      cv::subtract(rows.row(r), mean, o);
      o *= inv_scale;
    }
    return out;
  }
};

void checkClip(const ClipFeatures& clip) {
  if (clip.frames.empty() || clip.frames.rows < 1 || clip.frames.cols < 1)
    throw Error(clip.name.empty() ? "action" : clip.name, "clip has no frames");
  if (clip.frames.type() != CV_32F)
    throw Error(clip.name.empty() ? "action" : clip.name, "frame descriptors must be CV_32F");
  if (cv::checkRange(clip.frames, true) == false)
    throw Error(clip.name.empty() ? "action" : clip.name, "frame descriptors hold NaN or Inf");
}

/// The common pipeline of both classifiers: per-frame z-scoring (optional), F-frame sequence
/// descriptor, PCA (optional). Fitted on the training clips only.
class Pipeline {
 public:
  Pipeline(const std::vector<ClipFeatures>& clips, const ActionOptions& options) : frames_(options.frames) {
    if (options.zscore) frame_scaler_ = fitFeatureScaling(clips);
    cv::Mat data = rawDescriptors(clips);
    if (options.pca_variance > 0 && data.rows > 1) {
      // All components, then the fewest whose eigenvalues hold pca_variance of the total (cv::PCA's own
      // retainedVariance constructor keeps one component fewer than that and at least 2).
      pca_ = cv::PCA(data, cv::noArray(), cv::PCA::DATA_AS_ROW, 0);
      const int keep = componentsForVariance(pca_.eigenvalues, options.pca_variance);
      pca_.eigenvectors = pca_.eigenvectors.rowRange(0, keep).clone();
      pca_.eigenvalues = pca_.eigenvalues.rowRange(0, keep).clone();
      use_pca_ = keep > 0;
    }
  }
  cv::Mat describe(const ClipFeatures& clip) const {
    checkClip(clip);
    ClipFeatures scaled;
    scaled.frames = applyFeatureScaling(frame_scaler_, clip.frames);
    scaled.name = clip.name;
    cv::Mat d = sequenceDescriptor(scaled, frames_);
    if (use_pca_) d = pca_.project(d);
    return d;
  }
  cv::Mat describeAll(const std::vector<ClipFeatures>& clips) const {
    cv::Mat out;
    for (const ClipFeatures& c : clips) out.push_back(describe(c));
    return out;
  }
  int components() const { return use_pca_ ? pca_.eigenvectors.rows : -1; }

 private:
  cv::Mat rawDescriptors(const std::vector<ClipFeatures>& clips) const {
    cv::Mat out;
    for (const ClipFeatures& c : clips) {
      ClipFeatures scaled;
      scaled.frames = applyFeatureScaling(frame_scaler_, c.frames);
      scaled.name = c.name;
      out.push_back(sequenceDescriptor(scaled, frames_));
    }
    return out;
  }
  int frames_;
  FeatureScaling frame_scaler_;
  cv::PCA pca_;
  bool use_pca_ = false;
};

class NearestNeighbour : public ClipClassifier {
 public:
  NearestNeighbour(const std::vector<ClipFeatures>& clips, int classes, const ActionOptions& options)
      : pipeline_(clips, options), classes_(classes), mirror_test_(options.mirror_test) {
    train_ = pipeline_.describeAll(clips);
    for (const ClipFeatures& c : clips) labels_.push_back(c.label);
    // Scale of the score: the median leave-one-out nearest-neighbour distance among the training clips.
    std::vector<double> nearest;
    for (int i = 0; i < train_.rows; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < train_.rows; ++j)
        if (j != i) best = std::min(best, cv::norm(train_.row(i), train_.row(j), cv::NORM_L2));
      if (std::isfinite(best)) nearest.push_back(best);
    }
    if (!nearest.empty()) {
      std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
      d_median_ = nearest[nearest.size() / 2];
    }
    if (!(d_median_ > 0)) d_median_ = 1.0;
  }
  int predict(const ClipFeatures& clip, double* score, std::vector<double>* scores) const override {
    std::vector<double> s = classScores(clip.frames, clip.name);
    if (mirror_test_ && !clip.mirrored.empty()) {
      const std::vector<double> m = classScores(clip.mirrored, clip.name);
      for (std::size_t c = 0; c < s.size(); ++c) s[c] = 0.5 * (s[c] + m[c]);
    }
    const int winner = static_cast<int>(std::max_element(s.begin(), s.end()) - s.begin());
    if (score) *score = s[static_cast<std::size_t>(winner)];
    if (scores) *scores = s;
    return winner;
  }
  /// Per class: 1 / (1 + d / d_median) of the nearest training clip of that class (0 without one).
  std::vector<double> classScores(const cv::Mat& frames, const std::string& name) const {
    ClipFeatures clip;
    clip.frames = frames;
    clip.name = name;
    const cv::Mat d = pipeline_.describe(clip);
    std::vector<double> best(static_cast<std::size_t>(classes_), std::numeric_limits<double>::infinity());
    for (int i = 0; i < train_.rows; ++i) {
      const double dist = cv::norm(d, train_.row(i), cv::NORM_L2);
      double& b = best[static_cast<std::size_t>(labels_[static_cast<std::size_t>(i)])];
      b = std::min(b, dist);
    }
    std::vector<double> out(best.size());
    for (std::size_t c = 0; c < best.size(); ++c)
      out[c] = std::isfinite(best[c]) ? 1.0 / (1.0 + best[c] / d_median_) : 0.0;
    return out;
  }
  int classes() const override { return classes_; }

 private:
  Pipeline pipeline_;
  int classes_;
  bool mirror_test_ = false;
  cv::Mat train_;
  std::vector<int> labels_;
  double d_median_ = 1.0;
};

/// One-vs-rest C-SVMs (cv::ml::SVM) on standardized sequence descriptors.
class OneVsRestSvm : public ClipClassifier {
 public:
  OneVsRestSvm(const std::vector<ClipFeatures>& clips, int classes, const ActionOptions& options)
      : pipeline_(clips, options), classes_(classes), mirror_test_(options.mirror_test) {
    cv::Mat data = pipeline_.describeAll(clips);
    scaler_.fit(data);
    data = scaler_.apply(data);
    machines_.resize(static_cast<std::size_t>(classes));
    signs_.assign(static_cast<std::size_t>(classes), 1.0f);
    for (int k = 0; k < classes; ++k) {
      cv::Mat y(data.rows, 1, CV_32S);
      int positives = 0;
      for (int i = 0; i < data.rows; ++i) {
        const bool pos = clips[static_cast<std::size_t>(i)].label == k;
        y.at<int>(i) = pos ? 1 : -1;
        positives += pos ? 1 : 0;
      }
      if (positives == 0 || positives == data.rows) continue;  // no boundary to learn: class never wins / always
      cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
      svm->setType(cv::ml::SVM::C_SVC);
      svm->setC(options.svm_c);
      if (options.svm_kernel == SvmKernel::Rbf) {
        svm->setKernel(cv::ml::SVM::RBF);
        svm->setGamma(1.0 / std::max(1, data.cols));  // libsvm's default 1 / features on standardized data
      } else {
        svm->setKernel(cv::ml::SVM::LINEAR);
      }
      svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 10000, 1e-6));
      svm->train(data, cv::ml::ROW_SAMPLE, y);
      // OpenCV's raw output sign depends on the label order it saw: calibrate it on the training set.
      cv::Mat raw;
      svm->predict(data, raw, cv::ml::StatModel::RAW_OUTPUT);
      double pos_mean = 0, neg_mean = 0;
      for (int i = 0; i < data.rows; ++i) (y.at<int>(i) > 0 ? pos_mean : neg_mean) += raw.at<float>(i);
      pos_mean /= positives;
      neg_mean /= (data.rows - positives);
      signs_[static_cast<std::size_t>(k)] = pos_mean >= neg_mean ? 1.0f : -1.0f;
      machines_[static_cast<std::size_t>(k)] = svm;
    }
  }
  int predict(const ClipFeatures& clip, double* score, std::vector<double>* scores) const override {
    std::vector<double> margin = margins(clip.frames, clip.name);
    if (mirror_test_ && !clip.mirrored.empty()) {
      const std::vector<double> m = margins(clip.mirrored, clip.name);
      for (std::size_t k = 0; k < margin.size(); ++k) margin[k] = 0.5 * (margin[k] + m[k]);
    }
    const int winner = static_cast<int>(std::max_element(margin.begin(), margin.end()) - margin.begin());
    auto squash = [](double m) { return std::isfinite(m) ? 1.0 / (1.0 + std::exp(-m)) : 0.0; };
    if (score) *score = squash(margin[static_cast<std::size_t>(winner)]);
    if (scores) {
      scores->resize(margin.size());
      for (std::size_t k = 0; k < margin.size(); ++k) (*scores)[k] = squash(margin[k]);
    }
    return winner;
  }
  int classes() const override { return classes_; }

 private:
  /// One-vs-rest margins (-inf for a class without a machine).
  std::vector<double> margins(const cv::Mat& frames, const std::string& name) const {
    ClipFeatures clip;
    clip.frames = frames;
    clip.name = name;
    const cv::Mat d = scaler_.apply(pipeline_.describe(clip));
    std::vector<double> margin(static_cast<std::size_t>(classes_), -std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < machines_.size(); ++k) {
      if (!machines_[k]) continue;
      cv::Mat raw;
      machines_[k]->predict(d, raw, cv::ml::StatModel::RAW_OUTPUT);
      margin[k] = signs_[k] * raw.at<float>(0);
    }
    return margin;
  }
  Pipeline pipeline_;
  int classes_;
  bool mirror_test_ = false;
  Standardizer scaler_;
  std::vector<cv::Ptr<cv::ml::SVM>> machines_;
  std::vector<float> signs_;
};

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void checkConfusion(const std::string& path, const cv::Mat& confusion, const std::vector<std::string>& names) {
  if (confusion.empty() || confusion.rows != confusion.cols || confusion.type() != CV_32S)
    throw Error(path, "confusion matrix must be square CV_32S");
  if (static_cast<std::size_t>(confusion.rows) != names.size())
    throw Error(path, "confusion matrix has " + std::to_string(confusion.rows) + " classes but " +
                          std::to_string(names.size()) + " names were given");
}

}  // namespace

int componentsForVariance(const cv::Mat& eigenvalues, double variance) {
  if (eigenvalues.empty()) return 0;
  cv::Mat ev;
  eigenvalues.reshape(1, static_cast<int>(eigenvalues.total())).convertTo(ev, CV_64F);
  const double total = cv::sum(ev)[0];
  if (!(total > 0)) return ev.rows;
  double cumulative = 0;
  for (int k = 0; k < ev.rows; ++k) {
    cumulative += ev.at<double>(k);
    if (cumulative >= variance * total * (1 - 1e-9)) return k + 1;
  }
  return ev.rows;
}

cv::Mat sequenceDescriptor(const ClipFeatures& clip, int frames) {
  const std::string source = clip.name.empty() ? "action" : clip.name;
  if (clip.frames.empty() || clip.frames.rows < 1 || clip.frames.cols < 1) throw Error(source, "clip has no frames");
  if (clip.frames.type() != CV_32F) throw Error(source, "frame descriptors must be CV_32F");
  if (frames < 1) throw Error(source, "sequence descriptor needs frames >= 1 (got " + std::to_string(frames) + ")");
  const int n = clip.frames.rows, w = clip.frames.cols;
  cv::Mat out(1, frames * w, CV_32F);
  for (int i = 0; i < frames; ++i) {
    // Linear index interpolation over [0, n-1], rounded to the nearest frame; one frame = the middle.
    const double t = frames == 1 ? 0.5 * (n - 1) : static_cast<double>(i) * (n - 1) / (frames - 1);
    const int idx = std::clamp(static_cast<int>(std::lround(t)), 0, n - 1);
    clip.frames.row(idx).copyTo(out.colRange(i * w, (i + 1) * w));
  }
  return out;
}

std::unique_ptr<ClipClassifier> trainClipClassifier(const std::vector<ClipFeatures>& clips, int classes,
                                                    const ActionOptions& options) {
  if (clips.empty()) throw Error("action", "no training clips");
  if (classes < 1) throw Error("action", "classes must be >= 1 (got " + std::to_string(classes) + ")");
  options.validate();
  const int width = clips.front().frames.cols;
  for (const ClipFeatures& c : clips) {
    checkClip(c);
    if (c.frames.cols != width)
      throw Error(c.name.empty() ? "action" : c.name, "frame descriptor width " + std::to_string(c.frames.cols) +
                                                          " differs from the first clip's " + std::to_string(width));
    if (c.label < 0 || c.label >= classes)
      throw Error(c.name.empty() ? "action" : c.name,
                  "label " + std::to_string(c.label) + " outside 0.." + std::to_string(classes - 1));
  }
  for (const ClipFeatures& c : clips)
    if (!c.mirrored.empty() && (c.mirrored.cols != width || c.mirrored.type() != CV_32F))
      throw Error(c.name.empty() ? "action" : c.name, "mirrored rows differ in width or type from the clip's");
  // Mirrored copies (action.mirror_train): one more training clip of the same label per clip.
  std::vector<ClipFeatures> expanded;
  const std::vector<ClipFeatures>* train = &clips;
  if (options.mirror_train) {
    expanded = clips;
    for (const ClipFeatures& c : clips) {
      if (c.mirrored.empty()) continue;
      ClipFeatures m = c;
      m.frames = c.mirrored;
      m.mirrored = cv::Mat();
      m.name = c.name + " (mirrored)";
      checkClip(m);
      expanded.push_back(std::move(m));
    }
    train = &expanded;
  }
  if (options.classifier == ActionClassifier::NearestNeighbour)
    return std::make_unique<NearestNeighbour>(*train, classes, options);
  if (options.classifier == ActionClassifier::Svm) return std::make_unique<OneVsRestSvm>(*train, classes, options);
  throw Error("action", "unknown classifier (names: nn, svm)");
}

std::vector<Split> protocolSplits(const std::vector<ClipFeatures>& clips, const std::string& protocol) {
  std::vector<Split> splits;
  if (protocol == "leave-one-person-out") {
    std::set<int> subjects;
    for (const ClipFeatures& c : clips) subjects.insert(c.subject);
    for (int s : subjects) {
      Split split;
      split.name = "subject " + std::to_string(s);
      for (std::size_t i = 0; i < clips.size(); ++i) (clips[i].subject == s ? split.test : split.train).push_back(i);
      splits.push_back(std::move(split));
    }
  } else if (protocol == "leave-one-sequence-out") {
    for (std::size_t k = 0; k < clips.size(); ++k) {
      Split split;
      split.name = clips[k].name.empty() ? "clip " + std::to_string(k) : clips[k].name;
      split.test.push_back(k);
      for (std::size_t i = 0; i < clips.size(); ++i)
        if (i != k) split.train.push_back(i);
      splits.push_back(std::move(split));
    }
  } else if (protocol == "cross-subject" || protocol.rfind("cross-subject:", 0) == 0) {
    // Li, Zhang & Liu 2010: subjects 1, 3, 5, 7, 9 train; 2, 4, 6, 8, 10 test. "cross-subject:1,3,5"
    // names the training subjects instead (datasets whose split is not odd / even).
    std::set<int> train_subjects;
    const bool named = protocol.size() > 13;
    if (named) {
      std::stringstream list(protocol.substr(14));
      std::string item;
      while (std::getline(list, item, ',')) {
        std::size_t used = 0;
        int v = -1;
        try {
          v = std::stoi(item, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != item.size() || v < 0)
          throw Error("action", "--train-subjects: '" + item + "' is not a subject number (e.g. 1,3,5)");
        train_subjects.insert(v);
      }
      if (train_subjects.empty()) throw Error("action", "--train-subjects: no subject given");
    }
    Split split;
    split.name = named ? "cross-subject (train subjects " + protocol.substr(14) + ", the others test)"
                       : "cross-subject (odd subjects train, even test)";
    for (std::size_t i = 0; i < clips.size(); ++i) {
      if (clips[i].subject < 0)
        throw Error(clips[i].name.empty() ? "action" : clips[i].name, "cross-subject protocol needs a subject number");
      const bool train = named ? train_subjects.count(clips[i].subject) > 0 : clips[i].subject % 2 == 1;
      (train ? split.train : split.test).push_back(i);
    }
    splits.push_back(std::move(split));
  } else {
    throw Error("action", "unknown protocol '" + protocol +
                              "' (names: leave-one-person-out, leave-one-sequence-out, cross-subject)");
  }
  return splits;
}

ActionScores evaluateProtocol(const std::vector<ClipFeatures>& clips, int classes, const std::string& protocol,
                              const ActionOptions& options) {
  if (clips.empty()) throw Error("action", "no clips to evaluate");
  return evaluateSplits(protocolSplits(clips, protocol), classes, protocol,
                        [&](const Split&) { return std::make_pair(&clips, options); });
}

ActionScores evaluateSplits(const std::vector<Split>& splits, int classes, const std::string& protocol,
                            const std::function<std::pair<const std::vector<ClipFeatures>*, ActionOptions>(const Split&)>& pick) {
  if (classes < 1) throw Error("action", "classes must be >= 1");
  ActionScores scores;
  scores.confusion = cv::Mat::zeros(classes, classes, CV_32S);
  double split_sum = 0;
  int split_count = 0;
  for (const Split& split : splits) {
    if (split.test.empty()) continue;
    if (split.train.empty()) throw Error("action", "protocol " + protocol + ": split '" + split.name + "' has no training clip");
    const auto [clips_ptr, options] = pick(split);
    const std::vector<ClipFeatures>& clips = *clips_ptr;
    std::vector<ClipFeatures> train;
    train.reserve(split.train.size());
    for (std::size_t i : split.train) train.push_back(clips[i]);
    const auto classifier = trainClipClassifier(train, classes, options);
    std::size_t correct = 0;
    for (std::size_t i : split.test) {
      const int truth = clips[i].label;
      if (truth < 0 || truth >= classes)
        throw Error(clips[i].name.empty() ? "action" : clips[i].name, "test clip without a valid label");
      const int predicted = classifier->predict(clips[i]);
      scores.confusion.at<int>(truth, predicted) += 1;
      correct += predicted == truth ? 1 : 0;
    }
    scores.tested += split.test.size();
    split_sum += static_cast<double>(correct) / static_cast<double>(split.test.size());
    ++split_count;
  }
  if (scores.tested == 0)
    throw Error("action", "protocol " + protocol + " leaves no clip to test (e.g. cross-subject with only odd subjects)");
  scores.accuracy = cv::trace(scores.confusion)[0] / static_cast<double>(scores.tested);
  scores.mean_split_accuracy = split_sum / split_count;
  scores.per_class.assign(static_cast<std::size_t>(classes), 0.0);
  for (int c = 0; c < classes; ++c) {
    const double row = cv::sum(scores.confusion.row(c))[0];
    scores.per_class[static_cast<std::size_t>(c)] = row > 0 ? scores.confusion.at<int>(c, c) / row : 0.0;
  }
  return scores;
}

void writeConfusionCsv(const std::string& path, const cv::Mat& confusion, const std::vector<std::string>& names) {
  checkConfusion(path, confusion, names);
  std::ostringstream out;
  out << "truth\\predicted";
  for (const std::string& n : names) out << ',' << csvField(n);
  out << '\n';
  for (int r = 0; r < confusion.rows; ++r) {
    out << csvField(names[static_cast<std::size_t>(r)]);
    for (int c = 0; c < confusion.cols; ++c) out << ',' << confusion.at<int>(r, c);
    out << '\n';
  }
  writeFileAtomic(path, out.str());
}

void writeConfusionPng(const std::string& path, const cv::Mat& confusion, const std::vector<std::string>& names) {
  checkConfusion(path, confusion, names);
  const int n = confusion.rows;
  const int cell = 40;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double font_scale = 0.45;
  int label_w = 0;
  for (const std::string& s : names) {
    int base = 0;
    label_w = std::max(label_w, cv::getTextSize(s, font, font_scale, 1, &base).width);
  }
  label_w += 10;
  // Axis titles: "predicted action" above the column labels, "true action" left of the row labels
  // (rotated), and what a cell holds under the matrix.
  const int title = 26;
  const int left = title + label_w, top = title + label_w;  // column labels are drawn rotated (vertical)
  const std::string caption = "cell: % of the true action's test clips given the predicted action";
  int base = 0;
  const int caption_w = cv::getTextSize(caption, font, font_scale, 1, &base).width + 8;
  cv::Mat image(top + n * cell + 10 + title, std::max(left + n * cell + 10, caption_w), CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (int r = 0; r < n; ++r) {
    const double row_sum = cv::sum(confusion.row(r))[0];
    for (int c = 0; c < n; ++c) {
      const double v = row_sum > 0 ? confusion.at<int>(r, c) / row_sum : 0.0;
      const int shade = static_cast<int>(std::lround(255 * (1.0 - v)));
      const cv::Rect box(left + c * cell, top + r * cell, cell, cell);
      cv::rectangle(image, box, cv::Scalar(255, shade, shade), cv::FILLED);  // white -> blue (BGR)
      cv::rectangle(image, box, cv::Scalar(200, 200, 200), 1);
      if (confusion.at<int>(r, c) > 0) {
        const std::string text = std::to_string(static_cast<int>(std::lround(100 * v)));
        cv::putText(image, text, cv::Point(box.x + 6, box.y + cell / 2 + 5), font, font_scale,
                    v > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      }
    }
    cv::putText(image, names[static_cast<std::size_t>(r)], cv::Point(title + 4, top + r * cell + cell / 2 + 5), font,
                font_scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Column labels: written horizontally on a strip, rotated 90 degrees into place.
  cv::Mat strip(cell * n, label_w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int c = 0; c < n; ++c)
    cv::putText(strip, names[static_cast<std::size_t>(c)], cv::Point(4, c * cell + cell / 2 + 5), font, font_scale,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);  // label_w x n*cell, text reads bottom-up
  rotated.copyTo(image(cv::Rect(left, title, n * cell, label_w)));
  const double title_scale = 0.55;
  const cv::Scalar ink(0, 0, 0);
  cv::putText(image, "predicted action", cv::Point(left, title - 8), font, title_scale, ink, 1, cv::LINE_AA);
  {
    const std::string t = "true action";
    const int w = cv::getTextSize(t, font, title_scale, 1, &base).width + 8;
    cv::Mat vertical(title, w, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(vertical, t, cv::Point(4, title - 8), font, title_scale, ink, 1, cv::LINE_AA);
    cv::Mat r;
    cv::rotate(vertical, r, cv::ROTATE_90_COUNTERCLOCKWISE);  // title x w
    const int y = std::min(top, std::max(0, image.rows - r.rows));
    const int h = std::min(r.rows, image.rows - y);
    r(cv::Rect(0, r.rows - h, r.cols, h)).copyTo(image(cv::Rect(0, y, r.cols, h)));
  }
  cv::putText(image, caption, cv::Point(4, top + n * cell + 10 + title - 8), font, font_scale, cv::Scalar(80, 80, 80), 1,
              cv::LINE_AA);
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.tempPath(), image);
  } catch (const cv::Exception& e) {
    throw Error(path, std::string("cannot write the PNG: ") + e.what());
  }
  if (!ok) throw Error(path, "cannot write the PNG");
  file.commit();
}

}  // namespace rgbd_people::action
