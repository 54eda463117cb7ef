// Slip sensing accuracy and speed on simulated sequences (thesis 4.3): a
// grasped object's face with a partly visible label, one laser line, slips
// of 0.2–1.0 mm and turns of 1–2° at programmed frames; fresh noise in
// every frame; distances 300–1000 mm, label sizes and face tilts varied,
// the hidden edge on either side. Then the time per 640×480 frame on one
// thread against the thesis's feature steps done with stock OpenCV calls.
//   build/bench/bench_slip [frames=40]   (0: the speed only)
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "monosl/core/sensor_design.h"
#include "monosl/io/status_names.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"
#include "timing.h"

using namespace monosl;

namespace {

sim::RenderOptions Rendering() {
  sim::RenderOptions o;
  o.camera.supersampling = 3;
  o.camera.jitter = true;
  o.camera.speckle_contrast = 0.2;
  return o;
}

struct Case {
  const char* name;
  std::map<std::string, std::string> parameters;
};

struct Errors {
  double sum_sq = 0, max = 0, rot_max = 0, width_max = 0;
  int n = 0, missed_events = 0, false_events = 0, unmeasured = 0;
  void Add(double slip_error, double rotation_error, double width_error) {
    sum_sq += slip_error * slip_error;
    max = std::max(max, std::abs(slip_error));
    rot_max = std::max(rot_max, std::abs(rotation_error));
    width_max = std::max(width_max, std::abs(width_error));
    ++n;
  }
  double Rms() const { return n ? std::sqrt(sum_sq / n) : NAN; }
};

// Errors of the slip along the face (`plane`) and of the whole 3D displacement (`full`).
void RunCase(const Sensor& sensor, const Case& c, int frames, uint64_t seed, Errors* plane, Errors* full) {
  std::map<std::string, std::string> parameters = c.parameters;
  parameters["frames"] = std::to_string(frames);
  const sim::SimulationCase simulation = sim::BuildBuiltinScene("slip_sequence", sensor, parameters);
  const double width = simulation.truth["visible_edge_mm"].get<double>();
  slip::SlipTracker tracker(0.5);
  for (int k = 0; k < frames; ++k) {
    const cv::Mat image = sim::Renderer(sensor, simulation.views[k].scene, Rendering()).Render(seed * 1000 + k).image;
    const slip::FacePose pose = slip::EstimateFacePose(slip::DetectSlipFeatures(image, sensor), sensor);
    const slip::SlipReading reading = tracker.Update(pose);
    const auto& truth = simulation.truth["frames"][k];
    if (!reading.measured) {
      ++plane->unmeasured;
      std::printf("    frame %d: %s (%s)\n", k, io::ToString(reading.status), reading.reason.c_str());
      continue;
    }
    const double rotation_error = reading.rotation_deg - truth["rotation_deg"].get<double>();
    plane->Add(reading.slip_mm - truth["slip_mm"].get<double>(), rotation_error, reading.edge_length_mm - width);
    full->Add(reading.displacement_mm - truth["slip_mm"].get<double>(), rotation_error, reading.edge_length_mm - width);
    const bool event = truth["event"].get<bool>();
    plane->missed_events += event && !reading.event;
    plane->false_events += !event && reading.event;
  }
}

// The thesis's feature steps (Fig. 4-4, 4-5) with stock OpenCV calls:
// Gaussian filter, threshold, Canny, probabilistic Hough lines for the
// edges, and the stripe's brightest pixel per column for the laser.
void BaselineFrame(const cv::Mat& image) {
  cv::Mat blurred, binary, edges;
  cv::GaussianBlur(image, blurred, cv::Size(5, 5), 1.0);
  cv::threshold(blurred, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::Canny(binary, edges, 50, 150);
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(edges, lines, 1, CV_PI / 360, 60, 40, 5);
  std::vector<cv::Point2f> laser;
  for (int x = 0; x < image.cols; ++x) {
    double peak;
    cv::Point at;
    cv::minMaxLoc(image.col(x), nullptr, &peak, nullptr, &at);
    if (peak > 200) laser.emplace_back(static_cast<float>(x), static_cast<float>(at.y));
  }
  cv::Vec4f laser_line;
  if (laser.size() > 2) cv::fitLine(laser, laser_line, cv::DIST_L2, 0, 0.01, 0.01);
  bench::KeepAlive(lines);
  bench::KeepAlive(laser_line);
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 40;
  const Sensor sensor = BuiltinSensor("slip");
  const std::string events = "6,14,22,30";
  const std::vector<Case> cases = {
      {"300 mm, label 100, hidden bottom", {{"distance", "300"}, {"label_width", "100"}}},
      {"500 mm, label 100, hidden bottom", {{"distance", "500"}}},
      {"500 mm, label 60, hidden top", {{"distance", "500"}, {"label_width", "60"}, {"hidden", "top"}}},
      {"700 mm, label 150, tilt 20°/-15°", {{"distance", "700"}, {"label_width", "150"}, {"tilt_x", "20"}, {"tilt_y", "-15"}}},
      {"700 mm, label 80, hidden top, tilt -25°", {{"distance", "700"}, {"label_width", "80"}, {"hidden", "top"}, {"tilt_x", "-25"}}},
      {"1000 mm, label 150, hidden bottom", {{"distance", "1000"}, {"label_width", "150"}}},
      {"1000 mm, label 100, hidden top, tilt 15°", {{"distance", "1000"}, {"hidden", "top"}, {"tilt_y", "15"}}},
      {"400 mm, label 120, 2° turns", {{"distance", "400"}, {"label_width", "120"}, {"rotations", "2,0,2,0"}}},
  };
  std::printf("slip sequences: %d frames each at 1280×960 (the 'slip' sensor), events at frames %s: slips 0.2, 0.6, 0.4, 1.0 mm\n",
              frames, events.c_str());
  std::printf("%-42s | slip along the face  | 3D displacement      | rotation | edge  | events\n", "");
  std::printf("%-42s |                      | (eq. 4-24)           |          |       |\n", "");
  std::printf("%-42s |   rms     max mm     |   rms     max mm     |  max °   | max mm| missed false\n", "");
  int total_missed = 0, total_false = 0;
  for (size_t i = 0; i < cases.size() && frames > 0; ++i) {
    Case c = cases[i];
    c.parameters["event_frames"] = events;
    Errors full, plane;
    RunCase(sensor, c, frames, 17 + i, &plane, &full);
    std::printf("%-42s | %7.4f  %7.4f     | %7.4f  %7.4f     | %6.3f   | %5.3f | %3d %5d  %s\n", c.name, plane.Rms(), plane.max,
                full.Rms(), full.max, plane.rot_max, plane.width_max, plane.missed_events, plane.false_events,
                plane.unmeasured ? "(frames without a pose!)" : "");
    std::fflush(stdout);
    total_missed += plane.missed_events;
    total_false += plane.false_events;
  }
  std::printf("events: %d missed, %d false\n\n", total_missed, total_false);

  // Speed at 640×480 on one thread.
  cv::setNumThreads(1);
  SensorDesign design = BuiltinDesign("slip");  // the same optics with a quarter of the pixels
  design.image_width = 640;
  design.image_height = 480;
  design.pixel_pitch_um *= 2.0;
  const Sensor vga = DesignSensor(design);
  const sim::SimulationCase simulation = sim::BuildBuiltinScene("slip_sequence", vga, {{"frames", "2"}, {"event_frames", "1"},
                                                                                        {"slips", "0.5"}, {"rotations", "0"}});
  const cv::Mat image = sim::Renderer(vga, simulation.views[0].scene, Rendering()).Render(5).image;
  slip::SlipTracker tracker(0.5);
  slip::SlipReading reading;
  const double monosl_ms = bench::MedianMs([&] {
    reading = tracker.Update(slip::EstimateFacePose(slip::DetectSlipFeatures(image, vga), vga));
  }, 201);
  const double baseline_ms = bench::MedianMs([&] { BaselineFrame(image); }, 201);
  std::printf("speed at 640×480, one thread: monosl %.3f ms/frame (%.0f frames/s, status %s); "
              "baseline (blur, Otsu, Canny, HoughLinesP, brightest pixel per column) %.3f ms (%.0f frames/s); ratio %.2f\n",
              monosl_ms, 1000.0 / monosl_ms, io::ToString(reading.status), baseline_ms, 1000.0 / baseline_ms, monosl_ms / baseline_ms);
  return 0;
}
