// Speed of the virtual sensor: a 5-megapixel gap & flush frame with 2×2
// supersampling, on both cores and on one, next to a 2D baseline that only
// draws lines and adds noise with plain OpenCV calls (no ray casting).
//   build/bench/bench_simulator
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cstdio>

#include "monosl/core/sensor_design.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "timing.h"

int main() {
  using namespace monosl;
  const Sensor sensor = BuiltinSensor("thesis");
  const sim::SimulationCase scene = sim::BuildBuiltinScene("gapflush", sensor, {{"gap", "4"}, {"flush", "0.5"}});
  sim::RenderOptions options;  // defaults: 2×2 supersampling, blur, shot and read noise, 8 bit
  options.camera.speckle_contrast = 0.3;
  const sim::Renderer renderer(sensor, scene.views[0].scene, options);
  const int width = sensor.camera().width(), height = sensor.camera().height();

  const int threads = cv::getNumberOfCPUs();
  cv::setNumThreads(threads);
  const double both = bench::MedianMs([&] { bench::KeepAlive(renderer.Render(1).image); }, 5);
  cv::setNumThreads(1);
  const double one = bench::MedianMs([&] { bench::KeepAlive(renderer.Render(1).image); }, 3);
  // Baseline: the same frame faked in 2D — five anti-aliased lines, blur, noise.
  const double baseline = bench::MedianMs([&] {
    cv::Mat image(height, width, CV_32F, cv::Scalar(0.1));
    for (int i = 0; i < 5; ++i) {
      cv::line(image, {0, 260 + 370 * i}, {width - 1, 260 + 370 * i}, cv::Scalar(0.6), 3, cv::LINE_AA);
    }
    cv::GaussianBlur(image, image, cv::Size(0, 0), 0.5);
    cv::Mat noise(height, width, CV_32F);
    cv::randn(noise, 0.0, 0.01);
    image += noise;
    cv::Mat out;
    image.convertTo(out, CV_8U, 255.0);
    bench::KeepAlive(out);
  }, 5);
  cv::setNumThreads(threads);

  std::printf("simulator: %d×%d px (%.1f MP), 2×2 supersampling, gapflush scene\n", width, height, width * height / 1e6);
  std::printf("  render, %d threads   %8.1f ms   (target < 2000 ms)\n", threads, both);
  std::printf("  render, 1 thread    %8.1f ms   (speed-up %.2f×)\n", one, one / both);
  std::printf("  2D baseline, 1 thr  %8.1f ms   (ray-cast render / baseline = %.1f×)\n", baseline, both / baseline);
  return both < 2000.0 ? 0 : 1;
}
