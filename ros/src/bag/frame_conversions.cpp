// ROS message <-> rgbd_people conversions (rgbd_people_ros/frame_conversions.h).
#include "rgbd_people_ros/frame_conversions.h"

#include <sensor_msgs/PointField.h>
#include <sensor_msgs/distortion_models.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "rgbd_people/core/error.h"

namespace rgbd_people::ros_adapter {
namespace {
sensor_msgs::Image imageMessage(const cv::Mat& image, const std_msgs::Header& header, const char* encoding);

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool hostBigEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

std::uint16_t load16(const std::uint8_t* p, bool swap) {
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  return swap ? static_cast<std::uint16_t>((v >> 8) | (v << 8)) : v;
}

std::uint32_t load32(const std::uint8_t* p, bool swap) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if (swap) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  return v;
}

float loadFloat(const std::uint8_t* p, bool swap) {
  const std::uint32_t bits = load32(p, swap);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::string sizeText(long long w, long long h) { return std::to_string(w) + "x" + std::to_string(h); }

/// Checks an image message's size, step and data length for `bytes_per_pixel`.
void checkImageLayout(const sensor_msgs::Image& image, int bytes_per_pixel, const std::string& topic) {
  if (image.width == 0 || image.height == 0)
    throw Error(topic, "image is " + sizeText(image.width, image.height) + " (empty)");
  if (image.width > static_cast<std::uint32_t>(std::numeric_limits<int>::max() / 4) ||
      image.height > static_cast<std::uint32_t>(std::numeric_limits<int>::max() / 4))
    throw Error(topic, "image size " + sizeText(image.width, image.height) + " is too large");
  const std::uint64_t row = static_cast<std::uint64_t>(image.width) * bytes_per_pixel;
  if (image.step < row)
    throw Error(topic, "image step " + std::to_string(image.step) + " is shorter than a row of " +
                           std::to_string(image.width) + " " + image.encoding + " pixels (" + std::to_string(row) +
                           " bytes)");
  const std::uint64_t need = static_cast<std::uint64_t>(image.step) * image.height;
  if (image.data.size() < need)
    throw Error(topic, "image data holds " + std::to_string(image.data.size()) + " bytes, step x height needs " +
                           std::to_string(need) + " (truncated message)");
}

void checkFinite(double v, const char* what, const std::string& topic) {
  if (!std::isfinite(v)) throw Error(topic, std::string("camera info ") + what + " is not finite");
}

/// Intrinsics for a (w, h) image from intrinsics of another size with the same aspect ratio.
Intrinsics fitToImage(const Intrinsics& k, int w, int h, const std::string& topic) {
  if (k.width == w && k.height == h) return k;
  if (static_cast<long long>(k.width) * h != static_cast<long long>(k.height) * w)
    throw Error(topic, "camera info is for " + sizeText(k.width, k.height) + " but the image is " + sizeText(w, h) +
                           ": the aspect ratios differ");
  return k.resized(w, h);
}

struct CloudField {
  int offset = -1;
  std::uint8_t datatype = 0;
};

CloudField findField(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return {static_cast<int>(f.offset), f.datatype};
  return {};
}

std::string fieldNames(const sensor_msgs::PointCloud2& cloud) {
  std::string names;
  for (const auto& f : cloud.fields) names += (names.empty() ? "" : ", ") + f.name;
  return names.empty() ? std::string("none") : names;
}

}  // namespace

// ---- time -------------------------------------------------------------------------------------------

double toSeconds(const ros::Time& time) { return static_cast<double>(time.sec) + 1e-9 * static_cast<double>(time.nsec); }

ros::Time toRosTime(double seconds, const std::string& source) {
  if (!std::isfinite(seconds)) throw Error(source, "time stamp is not finite");
  if (seconds < 0) throw Error(source, "time stamp " + std::to_string(seconds) + " s is negative (ROS times are >= 0)");
  if (seconds >= 4294967295.0) throw Error(source, "time stamp " + std::to_string(seconds) + " s is beyond the ROS time range");
  double whole = std::floor(seconds);
  long long nsec = std::llround((seconds - whole) * 1e9);
  if (nsec >= 1000000000LL) {
    whole += 1;
    nsec -= 1000000000LL;
  }
  return ros::Time(static_cast<std::uint32_t>(whole), static_cast<std::uint32_t>(nsec));
}

std_msgs::Header headerOf(const Frame& frame) {
  std_msgs::Header h;
  h.stamp = toRosTime(frame.stamp, frame.source.empty() ? "frame " + std::to_string(frame.index) : frame.source);
  h.frame_id = frame.frame_id;
  h.seq = frame.index >= 0 ? static_cast<std::uint32_t>(frame.index) : 0u;
  return h;
}

// ---- messages -> frames -----------------------------------------------------------------------------

Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, const std::string& topic, int image_width,
                                    int image_height) {
  const auto& K = info.K;
  checkFinite(K[0], "fx (K[0])", topic);
  checkFinite(K[4], "fy (K[4])", topic);
  checkFinite(K[2], "cx (K[2])", topic);
  checkFinite(K[5], "cy (K[5])", topic);
  if (!(K[0] > 0) || !(K[4] > 0))
    throw Error(topic, "camera info has zero or negative focal lengths (K[0] = " + std::to_string(K[0]) +
                           ", K[4] = " + std::to_string(K[4]) + "): the camera is uncalibrated");
  Intrinsics k{K[0], K[4], K[2], K[5], static_cast<int>(info.width), static_cast<int>(info.height)};
  if (info.width > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      info.height > static_cast<std::uint32_t>(std::numeric_limits<int>::max()))
    throw Error(topic, "camera info size " + sizeText(info.width, info.height) + " is too large");
  if (image_width > 0 && image_height > 0) {
    if (k.width == 0 && k.height == 0) {
      k.width = image_width;
      k.height = image_height;
    }
    if (k.width <= 0 || k.height <= 0) throw Error(topic, "camera info size " + sizeText(k.width, k.height) + " is invalid");
    k = fitToImage(k, image_width, image_height, topic);
  } else if (k.width <= 0 || k.height <= 0) {
    throw Error(topic, "camera info size " + sizeText(k.width, k.height) + " is invalid");
  }
  k.validate(topic);
  return k;
}

namespace {
/// Depth in metres from an image of `bytes_per_pixel`-byte samples, `toMetres(pixel bytes)` per pixel.
template <class ToMetres>
cv::Mat convertDepth(const sensor_msgs::Image& image, int bytes_per_pixel, const std::string& topic, ToMetres toMetres) {
  checkImageLayout(image, bytes_per_pixel, topic);
  cv::Mat depth(static_cast<int>(image.height), static_cast<int>(image.width), CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    const std::uint8_t* in = image.data.data() + static_cast<std::size_t>(v) * image.step;
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) out[u] = toMetres(in + bytes_per_pixel * u);
  }
  return depth;
}
}  // namespace

cv::Mat depthFromImage(const sensor_msgs::Image& image, const std::string& topic) {
  const std::string& enc = image.encoding;
  const bool swap = (image.is_bigendian != 0) != hostBigEndian();
  if (enc == "16UC1" || enc == "mono16")
    return convertDepth(image, 2, topic, [swap](const std::uint8_t* p) {
      const std::uint16_t mm = load16(p, swap);
      return mm == 0 ? kNaN : static_cast<float>(mm * 0.001);
    });
  if (enc == "32FC1")
    return convertDepth(image, 4, topic, [swap](const std::uint8_t* p) {
      const float z = loadFloat(p, swap);
      return std::isfinite(z) && z > 0.f ? z : kNaN;
    });
  throw Error(topic, "unsupported depth encoding '" + printableExcerpt(enc) +
                         "' (expected 16UC1 millimetres or 32FC1 metres)");
}

bool isCompressedDepth(const std::string& format) {
  std::string f = format;
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return f.find("compresseddepth") != std::string::npos;
}

sensor_msgs::Image imageFromCompressed(const sensor_msgs::CompressedImage& image, const std::string& topic) {
  std_msgs::Header header = image.header;
  if (image.data.empty()) throw Error(topic, "empty compressed image");
  if (isCompressedDepth(image.format)) {
    const std::size_t semi = image.format.find(';');
    std::string enc = image.format.substr(0, semi);
    enc.erase(std::remove_if(enc.begin(), enc.end(), [](unsigned char c) { return std::isspace(c); }), enc.end());
    if (image.format.find("rvl") != std::string::npos)
      throw Error(topic, "compressedDepth rvl is not supported (only png): republish the depth as 'compressedDepth png' or raw");
    constexpr std::size_t kHeader = 12;  // compressed_depth_image_transport's ConfigHeader: int32 format, float A, float B
    if (image.data.size() <= kHeader)
      throw Error(topic, "compressedDepth image of " + std::to_string(image.data.size()) + " bytes: truncated header");
    float quant[2];
    std::memcpy(quant, image.data.data() + 4, sizeof quant);
    const std::vector<std::uint8_t> png(image.data.begin() + kHeader, image.data.end());
    cv::Mat q;
    try {
      q = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      q.release();
    }
    if (q.empty() || q.type() != CV_16UC1)
      throw Error(topic, "compressedDepth data does not decode to a 16-bit single-channel PNG");
    if (enc == "16UC1" || enc == "mono16") return imageMessage(q, header, "16UC1");
    if (enc == "32FC1") {
      if (!std::isfinite(quant[0]) || !std::isfinite(quant[1]))
        throw Error(topic, "compressedDepth 32FC1 with non-finite quantisation parameters");
      cv::Mat z(q.size(), CV_32FC1);
      for (int v = 0; v < q.rows; ++v) {
        const std::uint16_t* in = q.ptr<std::uint16_t>(v);
        float* out = z.ptr<float>(v);
        for (int u = 0; u < q.cols; ++u) out[u] = in[u] ? quant[0] / (float(in[u]) - quant[1]) : kNaN;
      }
      return imageMessage(z, header, "32FC1");
    }
    throw Error(topic, "compressedDepth of encoding '" + printableExcerpt(enc) + "' (expected 16UC1 or 32FC1)");
  }
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(image.data, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    bgr.release();
  }
  if (bgr.empty())
    throw Error(topic, "compressed image (format '" + printableExcerpt(image.format) + "') does not decode as JPEG or PNG");
  return imageMessage(bgr, header, "bgr8");
}

cv::Mat colorFromImage(const sensor_msgs::Image& image, const std::string& topic) {
  const std::string& enc = image.encoding;
  int channels = 0;
  int code = -1;  // cvtColor code to BGR, -1 = copy
  if (enc == "bgr8") channels = 3;
  else if (enc == "rgb8") channels = 3, code = cv::COLOR_RGB2BGR;
  else if (enc == "bgra8") channels = 4, code = cv::COLOR_BGRA2BGR;
  else if (enc == "rgba8") channels = 4, code = cv::COLOR_RGBA2BGR;
  else if (enc == "mono8" || enc == "8UC1") channels = 1, code = cv::COLOR_GRAY2BGR;
  else
    throw Error(topic, "unsupported colour encoding '" + printableExcerpt(enc) +
                           "' (expected bgr8, rgb8, bgra8, rgba8 or mono8)");
  checkImageLayout(image, channels, topic);
  // A view of the message's bytes (read only), converted into a new image.
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC(channels),
                     const_cast<std::uint8_t*>(image.data.data()), image.step);
  cv::Mat bgr;
  if (code < 0) bgr = view.clone();
  else cv::cvtColor(view, bgr, code);
  return bgr;
}

Frame frameFromImages(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& depth_info,
                      const sensor_msgs::Image* color, const sensor_msgs::CameraInfo* color_info,
                      const ImageTopics& topics) {
  Frame frame;
  frame.source = topics.depth;
  frame.depth = depthFromImage(depth, topics.depth);
  frame.depth_intrinsics = intrinsicsFromCameraInfo(depth_info, topics.depth_info, frame.depth.cols, frame.depth.rows);
  frame.stamp = toSeconds(depth.header.stamp);
  if (!depth.header.frame_id.empty()) frame.frame_id = depth.header.frame_id;
  if (color) {
    frame.color = colorFromImage(*color, topics.color);
    if (color_info)
      frame.color_intrinsics = intrinsicsFromCameraInfo(*color_info, topics.color_info, frame.color.cols, frame.color.rows);
    else
      frame.color_intrinsics = fitToImage(frame.depth_intrinsics, frame.color.cols, frame.color.rows, topics.color);
  }
  frame.validate();
  return frame;
}

Frame frameFromCloud(const sensor_msgs::PointCloud2& cloud, const std::string& topic,
                     const std::optional<Intrinsics>& fallback) {
  if (cloud.height <= 1)
    throw Error(topic, "unorganized cloud (" + sizeText(cloud.width, cloud.height) +
                           "): a frame needs an organized cloud (height > 1)");
  if (cloud.width == 0) throw Error(topic, "cloud is " + sizeText(cloud.width, cloud.height) + " (empty)");
  if (cloud.width > 1u << 16 || cloud.height > 1u << 16)
    throw Error(topic, "cloud size " + sizeText(cloud.width, cloud.height) + " is too large for an image");
  const CloudField fx = findField(cloud, "x"), fy = findField(cloud, "y"), fz = findField(cloud, "z");
  if (fx.offset < 0 || fy.offset < 0 || fz.offset < 0)
    throw Error(topic, "cloud has no x, y, z fields (fields: " + fieldNames(cloud) + ")");
  for (const CloudField* f : {&fx, &fy, &fz})
    if (f->datatype != sensor_msgs::PointField::FLOAT32)
      throw Error(topic, "cloud x, y, z must be float32 (datatype " + std::to_string(sensor_msgs::PointField::FLOAT32) +
                             "), found datatype " + std::to_string(f->datatype));
  CloudField frgb = findField(cloud, "rgb");
  if (frgb.offset < 0) frgb = findField(cloud, "rgba");
  if (frgb.offset >= 0 && frgb.datatype != sensor_msgs::PointField::FLOAT32 &&
      frgb.datatype != sensor_msgs::PointField::UINT32 && frgb.datatype != sensor_msgs::PointField::INT32)
    throw Error(topic, "cloud rgb field must be a packed 32-bit value, found datatype " + std::to_string(frgb.datatype));
  const CloudField* all_fields[] = {&fx, &fy, &fz, &frgb};
  for (const CloudField* f : all_fields)
    if (f->offset >= 0 && static_cast<std::uint64_t>(f->offset) + 4 > cloud.point_step)
      throw Error(topic, "cloud field at offset " + std::to_string(f->offset) + " lies outside point_step " +
                             std::to_string(cloud.point_step));
  if (static_cast<std::uint64_t>(cloud.point_step) * cloud.width > cloud.row_step)
    throw Error(topic, "cloud row_step " + std::to_string(cloud.row_step) + " is shorter than width x point_step (" +
                           std::to_string(static_cast<std::uint64_t>(cloud.point_step) * cloud.width) + ")");
  const std::uint64_t need = static_cast<std::uint64_t>(cloud.row_step) * cloud.height;
  if (cloud.data.size() < need)
    throw Error(topic, "cloud data holds " + std::to_string(cloud.data.size()) + " bytes, row_step x height needs " +
                           std::to_string(need) + " (truncated message)");

  const bool swap = (cloud.is_bigendian != 0) != hostBigEndian();
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  Frame frame;
  frame.source = topic;
  frame.stamp = toSeconds(cloud.header.stamp);
  if (!cloud.header.frame_id.empty()) frame.frame_id = cloud.header.frame_id;
  frame.points.create(h, w, CV_32FC3);
  frame.depth.create(h, w, CV_32FC1);
  if (frgb.offset >= 0) frame.color.create(h, w, CV_8UC3);
  std::size_t valid = 0;
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = cloud.data.data() + static_cast<std::size_t>(v) * cloud.row_step;
    auto* prow = frame.points.ptr<cv::Vec3f>(v);
    float* drow = frame.depth.ptr<float>(v);
    cv::Vec3b* crow = frgb.offset >= 0 ? frame.color.ptr<cv::Vec3b>(v) : nullptr;
    for (int u = 0; u < w; ++u) {
      const std::uint8_t* pt = row + static_cast<std::size_t>(u) * cloud.point_step;
      const float x = loadFloat(pt + fx.offset, swap), y = loadFloat(pt + fy.offset, swap), z = loadFloat(pt + fz.offset, swap);
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
        prow[u] = cv::Vec3f(x, y, z);
        drow[u] = z > 0.f ? z : kNaN;
        if (z > 0.f) ++valid;
      } else {
        prow[u] = cv::Vec3f(kNaN, kNaN, kNaN);
        drow[u] = kNaN;
      }
      if (crow) {
        const std::uint32_t c = load32(pt + frgb.offset, swap);  // 0xAARRGGBB
        crow[u] = cv::Vec3b(static_cast<std::uint8_t>(c & 0xff), static_cast<std::uint8_t>((c >> 8) & 0xff),
                            static_cast<std::uint8_t>((c >> 16) & 0xff));
      }
    }
  }
  std::optional<Intrinsics> k;
  if (valid >= 100) {
    try {
      k = estimateIntrinsicsFromPoints(frame.points, topic);
    } catch (const Error&) {
      k.reset();
    }
  }
  if (!k) {
    if (!fallback)
      throw Error(topic, "cannot estimate intrinsics from the cloud (" + std::to_string(valid) +
                             " valid points, no pinhole fit) and no fallback intrinsics were given");
    fallback->validate(topic + " (fallback intrinsics)");
    k = fallback->width == w && fallback->height == h ? *fallback : fallback->resized(w, h);
  }
  frame.depth_intrinsics = *k;
  if (frame.hasColor()) frame.color_intrinsics = *k;
  frame.validate();
  return frame;
}

// ---- frames -> messages -----------------------------------------------------------------------------

namespace {
/// An image message holding a copy of `image`'s rows (no padding).
sensor_msgs::Image imageMessage(const cv::Mat& image, const std_msgs::Header& header, const char* encoding) {
  sensor_msgs::Image msg;
  msg.header = header;
  msg.width = static_cast<std::uint32_t>(image.cols);
  msg.height = static_cast<std::uint32_t>(image.rows);
  msg.encoding = encoding;
  msg.is_bigendian = hostBigEndian() ? 1 : 0;
  msg.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (int v = 0; v < image.rows; ++v)
    std::memcpy(msg.data.data() + static_cast<std::size_t>(v) * msg.step, image.ptr(v), msg.step);
  return msg;
}
}  // namespace

sensor_msgs::Image depthToImage(const cv::Mat& depth, const std_msgs::Header& header) {
  if (depth.type() != CV_32FC1 || depth.empty()) throw Error("depthToImage", "depth image must be a non-empty CV_32FC1 (metres)");
  return imageMessage(depth, header, "32FC1");
}

sensor_msgs::Image depthToImage16(const cv::Mat& depth, const std_msgs::Header& header) {
  if (depth.type() != CV_32FC1 || depth.empty()) throw Error("depthToImage16", "depth image must be a non-empty CV_32FC1 (metres)");
  cv::Mat mm(depth.size(), CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    const float* in = depth.ptr<float>(v);
    std::uint16_t* out = mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u)
      out[u] = std::isfinite(in[u]) && in[u] > 0.f && in[u] < 65.5355f ? std::uint16_t(std::lround(in[u] * 1000.0f)) : 0;
  }
  return imageMessage(mm, header, "16UC1");
}

sensor_msgs::CompressedImage depthToCompressed(const cv::Mat& depth, const std_msgs::Header& header) {
  const sensor_msgs::Image mm = depthToImage16(depth, header);
  const cv::Mat view(int(mm.height), int(mm.width), CV_16UC1, const_cast<std::uint8_t*>(mm.data.data()), mm.step);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", view, png)) throw Error("depthToCompressed", "PNG encoding failed");
  sensor_msgs::CompressedImage msg;
  msg.header = header;
  msg.format = "16UC1; compressedDepth png";
  msg.data.assign(12, 0);  // ConfigHeader: format INV_DEPTH (0), quantisation unused for 16UC1
  msg.data.insert(msg.data.end(), png.begin(), png.end());
  return msg;
}

sensor_msgs::CompressedImage colorToCompressed(const cv::Mat& bgr, const std_msgs::Header& header,
                                               const std::string& codec) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw Error("colorToCompressed", "colour image must be a non-empty CV_8UC3 (BGR)");
  if (codec != "jpeg" && codec != "png") throw Error("colorToCompressed", "codec must be jpeg or png, got '" + codec + "'");
  std::vector<std::uint8_t> data;
  const std::vector<int> params = codec == "jpeg" ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 90} : std::vector<int>{};
  if (!cv::imencode(codec == "jpeg" ? ".jpg" : ".png", bgr, data, params))
    throw Error("colorToCompressed", codec + " encoding failed");
  sensor_msgs::CompressedImage msg;
  msg.header = header;
  msg.format = "bgr8; " + codec + " compressed bgr8";
  msg.data = std::move(data);
  return msg;
}

sensor_msgs::Image colorToImage(const cv::Mat& bgr, const std_msgs::Header& header) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw Error("colorToImage", "colour image must be a non-empty CV_8UC3 (BGR)");
  return imageMessage(bgr, header, "bgr8");
}

sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const Intrinsics& k, const std_msgs::Header& header) {
  k.validate("cameraInfoFromIntrinsics");
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<std::uint32_t>(k.width);
  info.height = static_cast<std::uint32_t>(k.height);
  info.distortion_model = sensor_msgs::distortion_models::PLUMB_BOB;
  info.D.assign(5, 0.0);
  info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return info;
}

sensor_msgs::PointCloud2 cloudFromFrame(const Frame& frame, const std_msgs::Header& header) {
  const std::string src = frame.source.empty() ? "frame " + std::to_string(frame.index) : frame.source;
  cv::Mat points;
  if (frame.hasPoints()) {
    if (frame.points.type() != CV_32FC3) throw Error(src, "frame points must be CV_32FC3");
    points = frame.points;
  } else if (frame.hasDepth()) {
    if (frame.depth.type() != CV_32FC1) throw Error(src, "frame depth must be CV_32FC1 metres");
    frame.depth_intrinsics.validate(src + " (depth intrinsics)");
    points = depthToPoints(frame.depth, frame.depth_intrinsics);
  } else {
    throw Error(src, "the frame has neither points nor depth to publish as a cloud");
  }
  cv::Mat color;
  if (frame.hasColor()) {
    if (frame.color.type() != CV_8UC3) throw Error(src, "frame colour must be CV_8UC3 (BGR)");
    if (frame.color.size() == points.size()) color = frame.color;
    else cv::resize(frame.color, color, points.size(), 0, 0, cv::INTER_AREA);
  }
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  msg.width = static_cast<std::uint32_t>(points.cols);
  msg.height = static_cast<std::uint32_t>(points.rows);
  const char* names[] = {"x", "y", "z", "rgb"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = hostBigEndian() ? 1 : 0;
  msg.point_step = 16;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = false;
  msg.data.resize(static_cast<std::size_t>(msg.row_step) * msg.height);
  for (int v = 0; v < points.rows; ++v) {
    const auto* prow = points.ptr<cv::Vec3f>(v);
    const cv::Vec3b* crow = color.empty() ? nullptr : color.ptr<cv::Vec3b>(v);
    std::uint8_t* out = msg.data.data() + static_cast<std::size_t>(v) * msg.row_step;
    for (int u = 0; u < points.cols; ++u, out += 16) {
      std::memcpy(out, &prow[u][0], 12);
      std::uint32_t c = 0;
      if (crow) c = (std::uint32_t{crow[u][2]} << 16) | (std::uint32_t{crow[u][1]} << 8) | std::uint32_t{crow[u][0]};
      std::memcpy(out + 12, &c, 4);
    }
  }
  return msg;
}

// ---- transforms ---------------------------------------------------------------------------------------

geometry_msgs::Transform transformFromPose(const Pose& pose) {
  geometry_msgs::Transform t;
  const Eigen::Quaterniond q(pose.rotation());
  t.translation.x = pose.translation().x();
  t.translation.y = pose.translation().y();
  t.translation.z = pose.translation().z();
  t.rotation.w = q.w();
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  return t;
}

geometry_msgs::TransformStamped stampedTransform(const ros::Time& stamp, const std::string& parent, const std::string& child,
                                                 const Pose& pose) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = transformFromPose(pose);
  return t;
}

geometry_msgs::Pose poseMsgFromPose(const Pose& pose) {
  const geometry_msgs::Transform t = transformFromPose(pose);
  geometry_msgs::Pose p;
  p.position.x = t.translation.x;
  p.position.y = t.translation.y;
  p.position.z = t.translation.z;
  p.orientation = t.rotation;
  return p;
}

namespace {
Pose makePose(double x, double y, double z, const geometry_msgs::Quaternion& r, const std::string& source) {
  for (double v : {x, y, z, r.w, r.x, r.y, r.z})
    if (!std::isfinite(v)) throw Error(source, "transform holds a non-finite value");
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  const double n = q.norm();
  if (!(n > 1e-9)) throw Error(source, "transform rotation is a zero quaternion");
  q.coeffs() /= n;
  Pose pose = Pose::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}
}  // namespace

Pose poseFromTransform(const geometry_msgs::Transform& t, const std::string& source) {
  return makePose(t.translation.x, t.translation.y, t.translation.z, t.rotation, source);
}

Pose poseFromPoseMsg(const geometry_msgs::Pose& p, const std::string& source) {
  return makePose(p.position.x, p.position.y, p.position.z, p.orientation, source);
}

// ---- ground truth ------------------------------------------------------------------------------------

geometry_msgs::Point pointMsg(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

Eigen::Vector3d vectorFromPoint(const geometry_msgs::Point& m) { return {m.x, m.y, m.z}; }

rgbd_people_msgs::GroundTruth truthToMessage(const FrameTruth& truth, const std::string& world_frame) {
  rgbd_people_msgs::GroundTruth msg;
  msg.header.stamp = toRosTime(truth.stamp, "ground truth of frame " + std::to_string(truth.index));
  msg.header.frame_id = world_frame;
  msg.header.seq = truth.index >= 0 ? static_cast<std::uint32_t>(truth.index) : 0u;
  msg.frame_index = truth.index;
  for (const PersonTruth& p : truth.persons) {
    rgbd_people_msgs::PersonTruth m;
    m.id = p.id;
    m.head_world = pointMsg(p.head_world);
    m.centroid_world = pointMsg(p.centroid_world);
    m.head_camera = pointMsg(p.head_camera);
    m.centroid_camera = pointMsg(p.centroid_camera);
    m.height = p.height;
    m.box_x = p.box.x;
    m.box_y = p.box.y;
    m.box_width = p.box.width;
    m.box_height = p.box.height;
    m.visible_fraction = p.visible_fraction;
    m.occluded = p.occluded;
    msg.persons.push_back(m);
  }
  return msg;
}

FrameTruth truthFromMessage(const rgbd_people_msgs::GroundTruth& msg) {
  FrameTruth truth;
  truth.index = msg.frame_index;
  truth.stamp = toSeconds(msg.header.stamp);
  for (const rgbd_people_msgs::PersonTruth& m : msg.persons) {
    PersonTruth p;
    p.id = m.id;
    p.head_world = vectorFromPoint(m.head_world);
    p.centroid_world = vectorFromPoint(m.centroid_world);
    p.head_camera = vectorFromPoint(m.head_camera);
    p.centroid_camera = vectorFromPoint(m.centroid_camera);
    p.height = m.height;
    p.box = cv::Rect2d(m.box_x, m.box_y, m.box_width, m.box_height);
    p.visible_fraction = m.visible_fraction;
    p.occluded = m.occluded;
    truth.persons.push_back(p);
  }
  return truth;
}

}  // namespace rgbd_people::ros_adapter
