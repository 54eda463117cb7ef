// monosl.slip, monosl.circles, monosl.track.
#include <pybind11/stl.h>

#include <memory>

#include "bindings.h"
#include "convert.h"
#include "monosl/circles/ccda.h"
#include "monosl/io/circles_output.h"
#include "monosl/io/slip_output.h"
#include "monosl/io/track_output.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"
#include "monosl/track/tracker.h"
#include "option_tables.h"
#include "results.h"

namespace monosl::python {
namespace {

// A slip tracker with its sensor: frames in, one reading each.
class PySlipTracker {
 public:
  PySlipTracker(const Sensor& sensor, double threshold_mm) : sensor_(sensor), tracker_(threshold_mm) {}
  py::object Update(const py::handle& image) {
    const cv::Mat frame = ImageView(image, "SlipTracker.update image");
    nlohmann::json reading;
    {
      py::gil_scoped_release release;
      const slip::FacePose pose = slip::EstimateFacePose(slip::DetectSlipFeatures(frame, sensor_), sensor_);
      reading = io::SlipReadingToJson(tracker_.Update(pose), pose);
    }
    return MakeResult("SlipReading", reading);
  }
  void Reset() { tracker_.Reset(); }

 private:
  Sensor sensor_;
  slip::SlipTracker tracker_;
};

py::object Detect(const py::handle& image, const py::kwargs& kwargs) {
  circles::CircleOptions options;
  ApplyOptions(kwargs, CircleFields(), "circles.detect", &options);
  const cv::Mat frame = ImageView(image, "circles.detect image");
  std::vector<circles::Circle> found;
  {
    py::gil_scoped_release release;
    found = circles::CircleDetector(options).Detect(frame);
  }
  std::vector<std::vector<double>> rows;
  for (const circles::Circle& c : found) rows.push_back({c.centre.x(), c.centre.y(), c.radius});
  py::dict arrays;
  arrays["circles_xyr"] = Rows(rows, 3);
  return MakeResult("CirclesResult", io::CirclesToJson(found), arrays);
}

class PyTracker {
 public:
  explicit PyTracker(const track::TrackerOptions& options) : tracker_(options) {}
  py::object Update(const py::handle& image) {
    const cv::Mat frame = ImageView(image, "Tracker.update image");
    nlohmann::json state;
    {
      py::gil_scoped_release release;
      state = io::TrackStateToJson(tracker_.Update(frame));
    }
    return MakeResult("TrackState", state);
  }
  void Initialise(const py::handle& image, double x, double y, double r) {
    circles::Circle target;
    target.centre = Eigen::Vector2d(x, y);
    target.radius = r;
    tracker_.Initialise(ImageView(image, "Tracker.initialise image"), target);
  }

 private:
  track::CircleTracker tracker_;
};

}  // namespace

void BindObjects(py::module_& m) {
  py::module_ slip = m.def_submodule("slip", "Slippage sensing for a robot gripper (thesis chapter 4).");
  py::class_<PySlipTracker>(slip, "SlipTracker",
                            "Follows a grasped object's slip frame by frame from a partly visible rectangle on it and one laser line.")
      .def(py::init<const Sensor&, double>(), py::arg("sensor"), py::arg("threshold_mm") = slip::SlipTracker().threshold_mm(),
           "threshold_mm: a per-frame increment above it is a slip event.")
      .def("update", &PySlipTracker::Update, py::arg("image"), "The next frame → SlipReading (as one line of `monosl slip --json`).")
      .def("reset", &PySlipTracker::Reset, "Forgets the first frame: the next frame is the new reference.");

  py::module_ circles = m.def_submodule("circles", "Circular object detection (CCDA, thesis 3.3) with sub-pixel refinement.");
  circles.def("detect", &Detect, py::arg("image"),
              ("detect(image, **options) -> CirclesResult\n\nCircles in an image, best first. Arrays: circles_xyr (N×3 "
               "float64: x, y, radius in px). Options and defaults:\n" +
               OptionsDoc(CircleFields()))
                  .c_str());

  py::module_ track = m.def_submodule("track", "Colour + shape tracking of a round object (thesis 3.4).");
  py::class_<PyTracker>(track, "Tracker", "Follows a coloured round object through frames, fusing colour and shape.")
      .def(py::init([](const py::kwargs& kwargs) {
             track::TrackerOptions options;
             ApplyOptions(kwargs, TrackerFields(), "track.Tracker", &options);
             options.Check();
             return std::make_unique<PyTracker>(options);
           }),
           ("Tracker(**options); options and defaults:\n" + OptionsDoc(TrackerFields())).c_str())
      .def("update", &PyTracker::Update, py::arg("image"), "The next 8-bit BGR frame → TrackState (as `monosl track --json`).")
      .def("initialise", &PyTracker::Initialise, py::arg("image"), py::arg("x"), py::arg("y"), py::arg("r"),
           "Learns the target from a circle in a frame; the next update tracks it.");
}

}  // namespace monosl::python
