// The JSON object of a set of tracking metrics, shared by `eval mot` and `eval tracking`.
#pragma once

#include <nlohmann/json.hpp>

#include "rgbd_people/eval/hota.h"
#include "rgbd_people/eval/mot_eval.h"

namespace rgbd_people::cli {

/// mota, motp (py-motmetrics' distance form), motp_iou (with box2d), fp, fn, idsw, idsw_swap,
/// idsw_reentry, mt, pt, ml, frag, idf1, idp, idr, recall, precision and the counts behind them;
/// NaN ratios are null.
nlohmann::ordered_json motMetricsJson(const eval::MotMetrics& m, bool box2d);
/// hota, deta, assa, detre, detpr, assre, asspr, loca (means over alpha), hota0, loca0, hotaloca0, and
/// per alpha hota, deta, assa, loca, tp, fn, fp.
nlohmann::ordered_json hotaJson(const eval::HotaMetrics& h);

}  // namespace rgbd_people::cli
