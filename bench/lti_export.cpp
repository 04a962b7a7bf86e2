// Writes the exact propagator's LTI closed loop of a scenario as plain text matrices, so that
// another LTI tool (bench/whole_run.py runs scipy.signal.lsim on them) can simulate the same
// semi-discrete model: ż = A z + f, z(0) = z₀ (at rest), and the affine trace columns
// y = C z + c₀, all under no disturbance (the step scenarios). Files in OUTDIR: A.txt,
// f.txt, z0.txt, C.txt, c0.txt, columns.txt (the names of C's rows).
//
//   build/bench/flexarm_lti_export CONFIG OUTDIR [key=value ...]   (as flexsim's --set)
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/trace/linear_rows.hpp"

using namespace flexarm;

namespace {

void write(const std::string& path, const Eigen::MatrixXd& m)
{
  std::ofstream out(path);
  out.precision(17);
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? " " : "") << m(i, j);
    out << '\n';
  }
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CONFIG OUTDIR [key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    const std::string dir = argv[2];
    const config::Scenario sc = config::load_scenario(argv[1], std::vector<std::string>(argv + 3, argv + argc));
    const models::BuiltModel model = sc.spec->build();
    const dae::ClosedLoopDae dae(model.system, *model.controller, model.instrument);
    const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
    const trace::LinearRows rows(loop, dae, model.columns);
    const Eigen::VectorXd d = Eigen::VectorXd::Zero(model.system.n_actuators());
    write(dir + "/A.txt", analysis::system_matrix(loop));
    write(dir + "/f.txt", analysis::forcing(loop, d));
    write(dir + "/z0.txt", analysis::rest(loop, d));
    write(dir + "/C.txt", rows.affine_by_z());
    write(dir + "/c0.txt", rows.affine_constant());
    std::ofstream names(dir + "/columns.txt");
    for (std::size_t j : rows.affine_columns()) names << model.columns[j].name << '\n';
    std::printf("%s: %td states, %td affine columns written to %s\n", argv[1], loop.size(), rows.affine_by_z().rows(),
                dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexarm_lti_export: %s\n", e.what());
    return 1;
  }
}
