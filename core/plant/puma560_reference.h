// Reference data of the Unimation PUMA 560, embedded so that the repository builds on its own.
//
// Origin: Peter Corke's Robotics Toolbox (roboticstoolbox-python 1.5.0, rtb.models.DH.Puma560,
// standard Denavit-Hartenberg convention), as exported to the project's shared reference file
// `reference/puma560.json`. The unit test Puma560Reference.MatchesSharedJson checks these
// constants against that file whenever it is present.
//
// Units: metres, radians, kilograms, kg m^2; motor-side quantities (Jm, B, Tc) are referred to
// the motor shaft, G is the gear ratio (motor turns per joint turn, signed).
//
// Standard DH: the transform from frame i-1 to frame i is
//   A_i(q) = Rz(q + offset) * Tz(d) * Tx(a) * Rx(alpha).
// Base and tool transforms are identity in the source; gravity is (0, 0, -9.81) m/s^2 in the
// base frame (z up).
#pragma once

namespace vs::puma560_ref {

struct Link {
  double a_m;          // DH link length
  double d_m;          // DH link offset
  double alpha_rad;    // DH link twist
  double offset_rad;   // joint angle offset (all 0 for this model)
  double qlim_rad[2];  // joint limits [low, high]
  double mass_kg;      // link mass (link 1: 0 in the source, see puma560_plant.cpp)
  double com_m[3];     // centre of mass in the link's DH frame
  double inertia[3];   // principal moments Ixx, Iyy, Izz about the COM, link frame axes (the
                       // source's products of inertia are all 0)
  double Jm;           // motor armature inertia, kg m^2 (motor side)
  double G;            // gear ratio
  double B;            // viscous friction, N m s / rad (motor side)
  double Tc[2];        // Coulomb friction, N m (motor side), for positive / negative velocity
};

inline constexpr Link kLinks[6] = {
    {0.0, 0.6718299999999999, 1.5707963267948966, 0.0, {-2.792526803190927, 2.792526803190927},
     0.0, {0.0, 0.0, 0.0}, {0.0, 0.35, 0.0}, 0.0002, -62.6111, 0.00148, {0.395, -0.435}},
    {0.4318, 0.0, 0.0, 0.0, {-0.7853981633974483, 3.9269908169872414},
     17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}, 0.0002, 107.815, 0.000817,
     {0.126, -0.071}},
    {0.0203, 0.15005, -1.5707963267948966, 0.0, {-3.9269908169872414, 0.7853981633974483},
     4.8, {-0.0203, -0.0141, 0.07}, {0.066, 0.086, 0.0125}, 0.0002, -53.7063, 0.00138,
     {0.132, -0.105}},
    {0.0, 0.4318, 1.5707963267948966, 0.0, {-1.9198621771937625, 2.9670597283903604},
     0.82, {0.0, 0.019, 0.0}, {0.0018, 0.0013, 0.0018}, 3.3e-05, 76.0364, 7.12e-05,
     {0.0112, -0.0169}},
    {0.0, 0.0, -1.5707963267948966, 0.0, {-1.7453292519943295, 1.7453292519943295},
     0.34, {0.0, 0.0, 0.0}, {0.0003, 0.0004, 0.0003}, 3.3e-05, 71.923, 8.26e-05,
     {0.00926, -0.0145}},
    {0.0, 0.0, 0.0, 0.0, {-4.642575810304916, 4.642575810304916},
     0.09, {0.0, 0.0, 0.032}, {0.00015, 0.00015, 4e-05}, 3.3e-05, 76.686, 3.67e-05,
     {0.00396, -0.0105}},
};

inline constexpr double kGravity[3] = {0.0, 0.0, -9.81};  // m/s^2, base frame

// Named poses of the toolbox (radians): zero angle, ready (arm straight up), stretch
// (horizontal forearm), nominal (table-top working pose).
inline constexpr double kQz[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
inline constexpr double kQr[6] = {0.0, 1.5707963267948966, -1.5707963267948966, 0.0, 0.0, 0.0};
inline constexpr double kQs[6] = {0.0, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0};
inline constexpr double kQn[6] = {0.0, 0.7853981633974483, -3.141592653589793, 0.0,
                                  0.7853981633974483, 0.0};

}  // namespace vs::puma560_ref
