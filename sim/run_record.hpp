#pragma once
// run_record: simulate's one-line result, defined once. The TSV line simulate prints, the
// columns of repro's runs.tsv (`simulate --record-columns`), the record postprocess reads from a
// run file, and the record attributes of the run file's /result all come from the field list
// in visit_record_fields, so adding a field here adds it everywhere.
#include "sim/arrest_run.hpp"

#include <cstdint>
#include <string>

namespace flowarrest::sim {

struct RunRecord {
    double mu_s = 0, tau_a = 0, p_a = 0;
    long n = 0;
    std::uint64_t seed = 0;
    bool arrested = false;
    double t_c = 0; // the arrest time, or the time reached when censored
    double t_max = 0, mu = 0, phi = 0, Z = 0;
    long steps = 0;
    double wall_seconds = 0;
};

// One field: its TSV column name and its /result attribute name (they differ only where the
// run-file layout predates the record: wall_seconds).
struct RecordFieldName {
    const char* column;
    const char* attribute;
};

// Calls visit(name, member) for every field in column order; member is a (const) reference
// to a double, long, std::uint64_t or bool. Works on const and mutable records.
template <class Record, class Visitor> void visit_record_fields(Record& r, Visitor&& visit) {
    visit(RecordFieldName{"mu_s", "mu_s"}, r.mu_s);
    visit(RecordFieldName{"tau_a", "tau_a"}, r.tau_a);
    visit(RecordFieldName{"p_a", "p_a"}, r.p_a);
    visit(RecordFieldName{"N", "N"}, r.n);
    visit(RecordFieldName{"seed", "seed"}, r.seed);
    visit(RecordFieldName{"arrested", "arrested"}, r.arrested);
    visit(RecordFieldName{"t_c", "t_c"}, r.t_c);
    visit(RecordFieldName{"t_max", "t_max"}, r.t_max);
    visit(RecordFieldName{"mu", "mu"}, r.mu);
    visit(RecordFieldName{"phi", "phi"}, r.phi);
    visit(RecordFieldName{"Z", "Z"}, r.Z);
    visit(RecordFieldName{"steps", "steps"}, r.steps);
    visit(RecordFieldName{"wall_s", "wall_seconds"}, r.wall_seconds);
}

// The record of a run as it stands (finished or not).
RunRecord make_run_record(const ArrestRun& run);

// The column names joined by tabs (no newline).
std::string record_columns_line();

} // namespace flowarrest::sim
