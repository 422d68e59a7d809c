// A servo iteration allocates nothing once the episode is under way: the five laws on the ideal
// camera, on the paper's 4 points and on a 3 x 3 grid, through an undistorted and a distorted
// lens. Its own executable, because it replaces the C library's allocation functions (malloc,
// calloc, realloc and the aligned ones, by symbol interposition) with ones that count before
// handing on to the C library's own: Eigen, OpenCV and Ceres allocate with malloc, and
// operator new is libstdc++'s, which calls malloc, so every heap allocation of the loop is
// counted. The loop's observer reads the count at each iteration; from the second iteration on
// (the first may set up what a law keeps) the count must not move.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "geometry/pose.h"
#include "plant/kinematic_plant.h"
#include "scene/target.h"

#ifdef __GLIBC__
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace vs {
namespace {

long allocations() {
#ifdef __GLIBC__
  return g_allocations.load(std::memory_order_relaxed);
#else
  return 0;
#endif
}

// The allocation count at each iteration, read where the loop shows it to observers (between
// measuring and moving). Its storage is reserved before the episode: the observer allocates
// nothing itself.
struct AllocationCounter final : EpisodeObserver {
  std::vector<long> at_iteration;
  AllocationCounter() { at_iteration.reserve(4096); }
  void on_iteration(const IterationState&) override {
    if (at_iteration.size() < at_iteration.capacity()) at_iteration.push_back(allocations());
  }
  // Allocations from the second iteration's observation to the last one's, per iteration.
  double per_iteration() const {
    const std::size_t n = at_iteration.size();
    if (n < 3) return 0;
    return double(at_iteration.back() - at_iteration[1]) / double(n - 2);
  }
};

// A law that allocates at every command: the counter must see it.
class AllocatingLaw final : public Controller {
 public:
  explicit AllocatingLaw(std::unique_ptr<Controller> law) : law_(std::move(law)) {}
  void reset(const Goal& goal) override { law_->reset(goal); }
  CommandStatus command(const Observation& obs, const Goal& goal, Twist* out) override {
    kept_ = std::make_unique<double>(obs.px(0, 0));
    return law_->command(obs, goal, out);
  }

 private:
  std::unique_ptr<Controller> law_;
  std::unique_ptr<double> kept_;
};

struct Case {
  std::string law;
  std::string homography = "linear";
  std::string homography_solver = "reference";
  int points_per_side = 2;  // 2: the paper's 4 points; 3: a 3 x 3 grid
  bool distorted = false;
  std::string name() const {
    std::string s = law + ", " + (points_per_side == 2 ? "4 points" : "3 x 3 grid") +
                    (distorted ? ", distorted lens" : "");
    if (homography != "linear") s += ", homography " + homography;
    if (homography_solver != "reference") s += ", solver " + homography_solver;
    return s;
  }
};

Target target_of(const Case& c) {
  Target t;
  if (c.points_per_side != 2) t.points_target_m = Target::square_grid(0.1, c.points_per_side);
  return t;
}

// The paper's focal length on a 640 x 480 image; with barrel distortion (specs/examples/
// random_pose_distortion.yaml's), undistorted for the controllers: the sensor's lens path.
Lens lens_of(const Case& c) {
  Intrinsics K;
  K.u0_px = 319.5;
  K.v0_px = 239.5;
  K.width_px = 640;
  K.height_px = 480;
  Distortion d;
  if (c.distorted) {
    d.k1 = -0.2;
    d.k2 = 0.05;
    d.p1 = 5e-4;
    d.p2 = -5e-4;
  }
  return Lens(K, d, true);
}

// An episode of `c` from a small displacement with 0.4 px of noise, two episodes in a row on
// the same pieces (as a sweep's thread runs them); the counts of the second.
AllocationCounter run(const Case& c, bool allocating = false) {
  const Lens lens = lens_of(c);
  ControllerOptions o;
  o.gains = Gains::Constant(0.15);
  o.intrinsics = lens.intrinsics();
  o.homography = c.homography;
  o.homography_solver = c.homography_solver;
  std::string why;
  std::unique_ptr<Controller> law = make_controller(c.law, o, &why);
  EXPECT_NE(law, nullptr) << c.name() << ": " << why;
  if (!law) return {};
  if (allocating) law = std::make_unique<AllocatingLaw>(std::move(law));
  KinematicPlant plant;
  NoiseModel noise;
  noise.sigma_px = 0.4;
  IdealCamera camera(lens, noise);
  Episode ep;
  ep.controller = c.law;
  ep.seed = 7;
  ep.T_goal_cam_initial.t = Eigen::Vector3d(0.03, -0.02, 0.02);
  ep.T_goal_cam_initial.R = rotation(Eigen::Vector3d(0.4, -0.3, 0.85).normalized(), 5 * M_PI / 180);
  EpisodeSetup setup;
  setup.target = target_of(c);
  setup.halt.max_iterations = 200;
  AllocationCounter first, second;
  run_episode(ep, setup, *law, plant, camera, &first);
  const EpisodeResult r = run_episode(ep, setup, *law, plant, camera, &second);
  EXPECT_GE(r.iterations, 10) << c.name() << ": too short an episode to judge";
  return second;
}

// Every law on both targets; the homography laws also with the closed-form solver (4 points)
// and OpenCV's homography, whose findHomography allocates at each call (reported, not held to
// zero), as do Ceres' refinements on more than 4 points.
std::vector<Case> cases(bool distorted) {
  std::vector<Case> out;
  for (int side : {2, 3})
    for (const char* law : {"ibvs", "hvs", "2.5d", "kd", "pcsh"}) {
      Case c;
      c.law = law;
      c.points_per_side = side;
      c.distorted = distorted;
      out.push_back(c);
      if (c.law == "hvs" || c.law == "2.5d" || c.law == "kd") {
        for (const char* h : {"opencv", "refined", "refined_transfer"}) {
          Case o = c;
          o.homography = h;
          out.push_back(o);
        }
        if (side == 2) {
          Case f = c;
          f.homography_solver = "closed_form";
          out.push_back(f);
        }
      }
    }
  return out;
}

// What OpenCV itself allocates for the distorted lens' two calls of an iteration
// (cv::projectPoints for the image pixels, cv::undistortPoints for the features), on Mats that
// wrap storage of the caller's, as camera/lens.cpp calls them.
double opencv_lens_allocations(const Lens& lens, int n) {
  Eigen::Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = Eigen::Vector3d(0.01 * i, -0.02 * i, 1.4);
  Eigen::Matrix2Xd px(2, n), undistorted(2, n);
  const Intrinsics& K = lens.intrinsics();
  const Distortion& d = lens.distortion();
  const cv::Matx33d camera(K.focal_px, 0, K.u0_px, 0, K.focal_px, K.v0_px, 0, 0, 1);
  const cv::Vec<double, 5> coefficients(d.k1, d.k2, d.p1, d.p2, d.k3);
  cv::Mat obj(n, 1, CV_64FC3, P.data()), img(n, 1, CV_64FC2, px.data()),
      dst(n, 1, CV_64FC2, undistorted.data());
  const long before = allocations();
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera, coefficients, img);
  cv::undistortPoints(img, dst, camera, coefficients, cv::noArray(), camera,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
  return double(allocations() - before);
}

bool held_to_zero(const Case& c) {
  return c.homography == "linear" ||
         (c.points_per_side == 2 && (c.homography == "refined" || c.homography == "refined_transfer"));
}

TEST(ServoAllocations, TheCounterSeesAnAllocationPerIteration) {
#ifndef __GLIBC__
  GTEST_SKIP() << "counts through glibc's __libc_malloc";
#endif
  const long before = allocations();
  void* volatile p = std::malloc(24);  // volatile: the pair is not optimized away
  std::free(p);
  int* volatile q = new int(3);
  delete q;
  EXPECT_EQ(allocations() - before, 2);
  Case c;
  c.law = "ibvs";
  // One allocation per command between the second iteration's observation and the last one's:
  // the commands of iterations 2 to n - 2 (the last iteration halts before commanding).
  const AllocationCounter n = run(c, /*allocating=*/true);
  ASSERT_GE(n.at_iteration.size(), 4u);
  EXPECT_EQ(n.at_iteration.back() - n.at_iteration[1], long(n.at_iteration.size()) - 3);
}

TEST(ServoAllocations, AnIterationAllocatesNothingThroughAnUndistortedLens) {
#ifndef __GLIBC__
  GTEST_SKIP() << "counts through glibc's __libc_malloc";
#endif
  for (const Case& c : cases(false)) {
    const AllocationCounter n = run(c);
    if (held_to_zero(c))
      EXPECT_EQ(n.per_iteration(), 0.0) << c.name() << ": " << n.per_iteration()
                                        << " allocations per iteration over "
                                        << n.at_iteration.size() << " iterations";
    else
      std::printf("%s: %.1f allocations per iteration\n", c.name().c_str(), n.per_iteration());
  }
}

// Through a distorted lens an iteration allocates what OpenCV's two calls allocate, and nothing
// of the loop's own.
TEST(ServoAllocations, ThroughADistortedLensOnlyOpenCvAllocates) {
#ifndef __GLIBC__
  GTEST_SKIP() << "counts through glibc's __libc_malloc";
#endif
  for (const Case& c : cases(true)) {
    const AllocationCounter n = run(c);
    const double opencv = opencv_lens_allocations(lens_of(c), target_of(c).size());
    EXPECT_GT(opencv, 0.0);
    if (held_to_zero(c))
      EXPECT_EQ(n.per_iteration(), opencv) << c.name() << ": " << n.per_iteration()
                                           << " allocations per iteration, OpenCV's " << opencv;
    else
      std::printf("%s: %.1f allocations per iteration (OpenCV's lens calls %.0f)\n",
                  c.name().c_str(), n.per_iteration(), opencv);
  }
}

}  // namespace
}  // namespace vs
