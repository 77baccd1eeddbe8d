// rnea_ur5.cpp -- time pinocchio::rnea on a 6-DoF UR5-like arm.
//
//   rnea_ur5 [CALLS [REPEATS]]        (defaults 1000000 and 7)
//
// Built header-only by scripts/bench-vs-pinocchio.sh. The model is assembled
// here from the standard DH table (no model file, no Boost.Serialization).
// The program first checks tau at a fixed reference state against values
// computed independently with Pinocchio's Python API (exits 1 if off by more
// than 1e-10), then times REPEATS loops of CALLS calls after a warm-up and
// prints `pinocchio_rnea_ns_median=...` (plus min and max) for the script.
#if __has_include(<pinocchio/multibody/model.hpp>)  // Pinocchio 2/3 header layout
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#else  // Pinocchio 4 keeps Model/Data behind one umbrella header
#include <pinocchio/multibody.hpp>
#endif
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Standard DH: A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta offsets 0.
constexpr double kPi = 3.14159265358979323846;
constexpr double kD[6] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
constexpr double kA[6] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
constexpr double kAlpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
constexpr double kSide = 0.06;        // m, square cross-section of every link bar
constexpr double kDensity = 2700.0;   // kg/m^3

// Joint frame i is DH frame i-1 turned by q_i about z. The constant part of
// A_i, Tz(d_i) Tx(a_i) Rx(alpha_i), is therefore where joint i+1 sits in
// joint frame i.
pinocchio::SE3 dh_constant(int i) {
  const Matrix3d rx = Eigen::AngleAxisd(kAlpha[i], Vector3d::UnitX()).toRotationMatrix();
  return pinocchio::SE3(rx, Vector3d(kA[i], 0.0, kD[i]));
}

// Link i: a uniform bar from the joint-frame origin O_{i-1} to O_i = (a_i, 0, d_i).
// Inertia about its centre: m*side^2/6 along the bar, m*(L^2+side^2)/12 across.
pinocchio::Inertia bar(int i) {
  const Vector3d end(kA[i], 0.0, kD[i]);
  const double len = end.norm();
  const double m = kDensity * kSide * kSide * len;
  const Vector3d e = end / len;
  const Matrix3d axial = e * e.transpose();
  const Matrix3d inertia = m * (len * len + kSide * kSide) / 12.0 * (Matrix3d::Identity() - axial) +
                           m * kSide * kSide / 6.0 * axial;
  return pinocchio::Inertia(m, 0.5 * end, inertia);
}

pinocchio::Model ur5_like() {
  pinocchio::Model model;
  model.name = "ur5like";
  model.gravity = pinocchio::Motion(Vector3d(0.0, 0.0, -9.81), Vector3d::Zero());
  pinocchio::JointIndex parent = 0;  // the universe
  pinocchio::SE3 placement = pinocchio::SE3::Identity();
  for (int i = 0; i < 6; ++i) {
    const std::string name = "joint" + std::to_string(i + 1);
    parent = model.addJoint(parent, pinocchio::JointModelRZ(), placement, name);
    model.appendBodyToJoint(parent, bar(i));
    placement = dh_constant(i);
  }
  return model;
}

// Mean ns per call over `calls` calls. q drifts by 1e-12 rad per call and the
// torques feed `sink`, so no call can be hoisted out of the loop or dropped.
double time_calls(const pinocchio::Model& model, pinocchio::Data& data, Vec6 q, const Vec6& v,
                  const Vec6& a, long calls, double& sink) {
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < calls; ++k) {
    q.array() += 1e-12;
    sink += pinocchio::rnea(model, data, q, v, a).sum();
  }
  const std::chrono::duration<double, std::nano> took = std::chrono::steady_clock::now() - start;
  return took.count() / double(calls);
}

}  // namespace

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 1000000L;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 7;
  if (calls < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: %s [CALLS>=1 [REPEATS>=1]]\n", argv[0]);
    return 2;
  }

  const pinocchio::Model model = ur5_like();
  pinocchio::Data data(model);

  // Reference state and torques (Pinocchio 4.1.0 Python, same model).
  Vec6 q, v, a, tau_ref;
  q << -2.8121, 1.8453, -2.1716, -1.2397, -1.9029, -0.2317;
  v << 1.9939, 0.3802, 1.2463, -1.1189, -0.2477, 1.3543;
  a << -0.5829, 4.3246, -0.7779, 2.264, 1.986, 0.0249;
  tau_ref << 0.640502764666053, -0.380557266705384, -18.0077774945069, -0.849755834602639,
      -0.0980914673216319, -0.000610423184977232;

  const Vec6 tau = pinocchio::rnea(model, data, q, v, a);
  const double err = (tau - tau_ref).cwiseAbs().maxCoeff();
  std::printf("tau [N m] = [");
  for (int i = 0; i < 6; ++i) std::printf("%s%.15g", i ? ", " : "", tau[i]);
  std::printf("]\nmax |tau - tau_ref| = %.3g\n", err);
  if (!(err <= 1e-10)) {
    std::fprintf(stderr, "rnea_ur5: model does not reproduce the reference torques\n");
    return 1;
  }

  double sink = 0.0;
  time_calls(model, data, q, v, a, 100000L, sink);  // warm-up, untimed
  std::vector<double> ns;
  for (int r = 0; r < repeats; ++r) ns.push_back(time_calls(model, data, q, v, a, calls, sink));
  std::printf("ns/call per repeat:");
  for (double x : ns) std::printf(" %.1f", x);
  std::printf("  (sink %.6g)\n", sink);
  if (!std::isfinite(sink)) return 1;

  std::sort(ns.begin(), ns.end());
  const int h = repeats / 2;
  const double median = repeats % 2 ? ns[h] : 0.5 * (ns[h - 1] + ns[h]);
  std::printf("pinocchio_rnea_ns_min=%.1f\npinocchio_rnea_ns_max=%.1f\n", ns.front(), ns.back());
  std::printf("pinocchio_rnea_ns_median=%.1f\n", median);
  return 0;
}
