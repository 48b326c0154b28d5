#include "sim/run_record.hpp"

#include <string>

namespace flowarrest::sim {

RunRecord make_run_record(const ArrestRun& run) {
    const RunResult r = run.result();
    const RunConfig& c = run.config();
    RunRecord rec;
    rec.mu_s = c.sim.contact.mu_s;
    rec.tau_a = c.tau_a;
    rec.p_a = c.p_a;
    rec.n = c.n;
    rec.seed = c.seed;
    rec.arrested = r.arrested;
    rec.t_c = r.arrested ? r.t_c : r.t_end;
    rec.t_max = r.t_max;
    rec.mu = r.mu;
    rec.phi = r.phi;
    rec.Z = r.Z;
    rec.steps = r.steps;
    rec.wall_seconds = r.wall_seconds;
    return rec;
}

std::string record_columns_line() {
    std::string line;
    const RunRecord none;
    visit_record_fields(none, [&](RecordFieldName name, const auto&) {
        if (!line.empty())
            line += '\t';
        line += name.column;
    });
    return line;
}

} // namespace flowarrest::sim
