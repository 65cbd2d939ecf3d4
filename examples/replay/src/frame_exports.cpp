#include "frame_exports.hpp"

#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/kitti/labels.hpp"

namespace otl::replay::detail {

std::string object_results(const pipeline::Pipeline& p, const kitti::Calibration& calibration) {
  std::string out;
  for (const pipeline::ClusterOutput& c : p.clusters()) {
    if (c.predicted_class < 0) continue;  // nothing learned yet: no prediction to export
    const kitti::ResultFields fields = kitti::result_fields(c.cluster.box, calibration);
    if (!fields.in_image) continue;
    out += kitti::format_object_result(kitti::kitti_type_name(c.predicted_class), fields, c.confidence);
  }
  return out;
}

std::vector<report::LabelledPoint> cluster_points(const pipeline::Pipeline& p) {
  std::vector<report::LabelledPoint> out;
  const PointView cloud = p.cloud();
  const auto clusters = p.clusters();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (const std::uint32_t i : p.cluster_indices(c)) {
      if (i >= cloud.size()) continue;
      const PointXYZI& q = cloud[i];
      out.push_back(report::LabelledPoint{q.x, q.y, q.z, q.intensity, clusters[c].predicted_class,
                                          static_cast<std::int32_t>(c)});
    }
  }
  return out;
}

std::vector<report::BevBox> truth_boxes(const kitti::Frame& frame) {
  std::vector<report::BevBox> out;
  for (const kitti::Label& label : frame.labels) {
    if (label.dont_care()) continue;
    report::BevBox box;
    box.box = kitti::label_box_velodyne(label, *frame.calibration);
    const std::int32_t cls = kitti::learning_class(label.type);
    box.predicted_class = cls >= 0 ? static_cast<std::uint32_t>(cls) : report::kUnlabelled;
    out.push_back(box);
  }
  return out;
}

}  // namespace otl::replay::detail
