// The paper's Table 1 (Goulos, Pachidis & Pilidis, JAHS 2014; ../shared/reference/
// goulos-2014-equations.md section 11): Bo 105 at 80 kt, stability and control derivatives
// identified from flight tests by AFDD, DLR and NAE (the paper's Ref. 35; Cramer-Rao bounds
// omitted) and the paper's own analysis, with where each sits in our linearisation
// (Derivatives::A, rows u v w p q r of the accelerations, columns u v w p q r; Derivatives::B,
// columns theta0 theta1s theta1c theta0tr). NaN: not identified. Control derivatives there are
// per % of full control travel, positive input collective up, stick aft, stick right; report.json
// gives ours so from the aircraft file's travel (table1_rad_per_percent, control_travel.hpp).
// One table for report.json's names, heliflex-report and the validation tests.
#pragma once

#include <limits>

namespace heliflex {

struct Table1Row {
  const char* name;
  const char* unit;  // the paper's
  bool control;      // from B (per % of travel in the paper), else from A
  int row, col;      // in A or B
  double afdd, dlr, nae, analysis;
};

inline constexpr double kTable1None = std::numeric_limits<double>::quiet_NaN();

inline constexpr Table1Row kTable1[] = {
    {"Xu", "1/s", false, 0, 0, -0.038, -0.059, -0.050, -0.0300},
    {"Yv", "1/s", false, 1, 1, -0.221, -0.170, -0.279, -0.1084},
    {"Zw", "1/s", false, 2, 2, -1.187, -0.998, -1.106, -0.9441},
    {"Mu", "rad/(m s)", false, 4, 0, kTable1None, 0.029, 0.0078, 0.0021},
    {"Mw", "rad/(m s)", false, 4, 2, 0.096, 0.053, 0.0696, 0.1350},
    {"Lv", "rad/(m s)", false, 3, 1, -0.207, -0.271, -0.270, -0.2562},
    {"Lw", "rad/(m s)", false, 3, 2, 0.168, 0.116, 0.116, 0.1207},
    {"Mp", "1/s", false, 4, 3, -0.998, -0.419, -1.414, -0.9433},
    {"Mq", "1/s", false, 4, 4, -4.493, -3.496, -2.992, -4.2184},
    {"Lp", "1/s", false, 3, 3, -8.779, -8.501, -7.048, -8.2558},
    {"Lq", "1/s", false, 3, 4, 3.182, 3.037, 4.454, 3.1646},
    {"Z_theta0", "m/(s2 %)", true, 2, 0, -0.388, -0.349, -0.337, -0.366},
    {"M_theta1s", "rad/(s2 %)", true, 4, 1, 0.098, 0.093, 0.0787, 0.078},
    {"L_theta1c", "rad/(s2 %)", true, 3, 2, 0.179, 0.185, 0.1361, 0.074},
    {"M_theta1c", "rad/(s2 %)", true, 4, 2, kTable1None, -0.009, 0.0106, 0.011},
    {"L_theta1s", "rad/(s2 %)", true, 3, 1, 0.073, 0.024, -0.005, -0.057},
};

}  // namespace heliflex
