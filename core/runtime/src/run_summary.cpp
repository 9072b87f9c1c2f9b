#include "furrow/runtime/run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "envelope_summary.hpp"
#include "event_summary.hpp"
#include "json_text.hpp"
#include "run_directory.hpp"

namespace furrow::runtime {

namespace {

std::string phase_json(const TimeDistribution& phase) {
  return "{\"mean\": " + json_number(phase.mean()) + ", \"p50\": " + json_number(phase.p50()) +
         ", \"p99\": " + json_number(phase.p99()) + ", \"max\": " + json_number(phase.max()) + "}";
}

const char* outcome_name(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::completed:
      return "completed";
    case RunOutcome::interrupted:
      return "interrupted";
    case RunOutcome::fault:
      return "fault";
    case RunOutcome::too_many_fallbacks:
      return "too_many_fallbacks";
    case RunOutcome::sensor_timeout:
      return "sensor_timeout";
  }
  return "unknown";
}

/// The fallback chain's switches and the ticks each source's command was written.
std::string chain_json(const RunReport& report) {
  std::string text = "{\"switches\": " + std::to_string(report.controller_switches) +
                     ", \"primary_ticks\": " + std::to_string(report.primary_ticks) +
                     ", \"hold_ticks\": " + std::to_string(report.hold_ticks) +
                     ", \"fallbacks\": [";
  for (std::size_t i = 0; i < report.fallback_controllers.size(); ++i) {
    const FallbackTicks& link = report.fallback_controllers[i];
    text += (i ? ", " : "") + std::string("{\"instance\": ") + json_string(link.instance) +
            ", \"type\": " + json_string(link.type) + ", \"ticks\": " + std::to_string(link.ticks) +
            "}";
  }
  return text + "]}";
}

}  // namespace

Status write_summary_json(const std::filesystem::path& path, const RunIdentity& identity,
                          const RunReport& report, int exit_code) {
  const PhaseTimes& t = report.timing;
  std::ostringstream json;
  json << "{\n"
       << "  \"furrow_version\": " << json_string(FURROW_VERSION) << ",\n"
       << "  \"config\": " << json_string(identity.config_path) << ",\n"
       << "  \"estimator\": " << json_string(identity.estimator_type) << ",\n"
       << "  \"controller\": " << json_string(identity.controller_type) << ",\n"
       << "  \"hardware\": " << json_string(identity.hardware_type) << ",\n"
       << "  \"mode\": " << json_string(identity.mode) << ",\n"
       << "  \"period_s\": " << json_number(identity.period_s) << ",\n"
       << "  \"seed\": " << identity.seed << ",\n"
       << "  \"outcome\": " << json_string(outcome_name(report.outcome)) << ",\n"
       << "  \"message\": " << json_string(report.message) << ",\n"
       << "  \"exit_code\": " << exit_code << ",\n"
       << "  \"ticks\": " << report.ticks << ",\n"
       << "  \"duration_s\": " << json_number(report.simulated_time_s) << ",\n"
       << "  \"tracking\": {\n"
       << "    \"source\": " << json_string(report.tracking_from_truth ? "truth" : "measured")
       << ",\n"
       << "    \"tractor\": " << tracking_json(report.tractor) << ",\n"
       << "    \"trailer\": " << tracking_json(report.trailer) << ",\n"
       << "    \"after_start\": " << after_start_json(report.envelope) << "\n"
       << "  },\n"
       << envelope_members_json(report.envelope) << "  \"timing_us\": {\n"
       << "    \"hw_read\": " << phase_json(t.hw_read_us) << ",\n"
       << "    \"est_feedback\": " << phase_json(t.est_feedback_us) << ",\n"
       << "    \"ctl_feedback\": " << phase_json(t.ctl_feedback_us) << ",\n"
       << "    \"hw_write\": " << phase_json(t.hw_write_us) << ",\n"
       << "    \"est_prepare\": " << phase_json(t.est_prepare_us) << ",\n"
       << "    \"ctl_prepare\": " << phase_json(t.ctl_prepare_us) << ",\n"
       << "    \"prepare\": " << phase_json(t.prepare_us) << ",\n"
       << "    \"feedback_latency\": " << phase_json(t.feedback_latency_us) << ",\n"
       << "    \"tick_compute\": " << phase_json(t.tick_compute_us) << ",\n"
       << "    \"jitter\": " << phase_json(t.jitter_us) << "\n"
       << "  },\n"
       << "  \"deadline_misses\": " << report.deadline_misses << ",\n"
       << "  \"overruns\": " << report.overruns << ",\n"
       << "  \"phase_deadline_misses\": " << report.phase_deadline_misses << ",\n"
       << "  \"fallbacks\": " << report.fallbacks << ",\n"
       << "  \"controller_chain\": " << chain_json(report) << ",\n"
       << "  \"estimator_health\": {\"longest_unhealthy_ticks\": "
       << report.longest_estimator_unhealthy_ticks << "},\n"
       << "  \"faults\": " << report.faults << ",\n"
       << "  \"estimator_failures\": " << report.estimator_failures << ",\n"
       << "  \"controller_failures\": " << report.controller_failures << ",\n"
       << "  \"prepare_failures\": {\"estimator\": " << report.estimator_prepare_failures
       << ", \"controller\": " << report.controller_prepare_failures << "},\n"
       << "  \"sensor\": {\"stale_reads\": " << report.stale_reads
       << ", \"longest_gap_s\": " << json_number(report.longest_sensor_gap_s) << "},\n"
       << "  \"scheduling\": {\"parallel_prepare\": "
       << (report.parallel_prepare ? "true" : "false")
       << ", \"realtime_priority\": " << report.realtime_priority_requested
       << ", \"realtime_priority_applied\": "
       << (report.realtime_priority_applied ? "true" : "false") << "},\n"
       << "  \"safe_stop\": {\"sent\": " << (report.safe_stop.sent ? "true" : "false")
       << ", \"result\": " << static_cast<int>(report.safe_stop.result.code)
       << ", \"message\": " << json_string(std::string(report.safe_stop.result.message)) << "},\n"
       << "  \"events\": " << events_json(report.events) << "\n"
       << "}\n";

  return write_file_atomically(path, json.str());
}

void print_result_table(std::ostream& out, const RunIdentity& identity, const RunReport& report) {
  auto cm = [](double metres) {
    std::ostringstream text;
    if (std::isfinite(metres)) {
      text << std::fixed << std::setprecision(2) << metres * 100.0;
    } else {
      text << "-";
    }
    return text.str();
  };
  auto us = [](double microseconds) {
    std::ostringstream text;
    if (std::isfinite(microseconds)) {
      text << std::fixed << std::setprecision(1) << microseconds;
    } else {
      text << "-";
    }
    return text.str();
  };
  const auto row = [&](const std::string& label, const std::string& a, const std::string& b,
                       const std::string& c) {
    out << "  " << std::left << std::setw(26) << label << std::right << std::setw(12) << a
        << std::setw(12) << b << std::setw(12) << c << "\n";
  };

  out << "\nfurrow run: " << identity.estimator_type << " + " << identity.controller_type << " on "
      << identity.hardware_type << " (" << identity.mode << ", " << identity.period_s
      << " s period, " << report.ticks << " ticks, " << report.simulated_time_s
      << " s): " << report.message << "\n\n";
  out << "  Euclidean error [cm] (" << (report.tracking_from_truth ? "truth" : "measured GNSS")
      << ")\n";
  row("", "straight", "curve", "max");
  row("tractor", cm(report.tractor.straight().mean()), cm(report.tractor.curve().mean()),
      cm(report.tractor.all().max()));
  row("trailer", cm(report.trailer.straight().mean()), cm(report.trailer.curve().mean()),
      cm(report.trailer.all().max()));
  row("paper NMHE-NMPC tractor", "16.65", "33.09", "");
  row("paper NMHE-NMPC trailer", "10.32", "25.01", "");
  row("paper ISL-LMPC tractor", "19.26", "37.01", "");
  row("paper ISL-LMPC trailer", "15.27", "33.33", "");
  out << "\n  Execution time [us]\n";
  const PhaseTimes& t = report.timing;
  row("", "estimator", "controller", "");
  row("preparation (mean)", us(t.est_prepare_us.mean()), us(t.ctl_prepare_us.mean()), "");
  row("feedback (mean)", us(t.est_feedback_us.mean()), us(t.ctl_feedback_us.mean()), "");
  row("preparation (p50, p99)", us(t.est_prepare_us.p50()) + ", " + us(t.est_prepare_us.p99()),
      us(t.ctl_prepare_us.p50()) + ", " + us(t.ctl_prepare_us.p99()), "");
  row("feedback (p50, p99)", us(t.est_feedback_us.p50()) + ", " + us(t.est_feedback_us.p99()),
      us(t.ctl_feedback_us.p50()) + ", " + us(t.ctl_feedback_us.p99()), "");
  row("preparation (max)", us(t.est_prepare_us.max()), us(t.ctl_prepare_us.max()), "");
  row("feedback (max)", us(t.est_feedback_us.max()), us(t.ctl_feedback_us.max()), "");
  out << "\n  feedback latency " << us(t.feedback_latency_us.mean()) << " us mean, "
      << us(t.feedback_latency_us.p50()) << " p50, " << us(t.feedback_latency_us.p99()) << " p99, "
      << us(t.feedback_latency_us.max()) << " us max; deadline misses " << report.deadline_misses
      << "; overruns " << report.overruns << "; fallbacks " << report.fallbacks << "; faults "
      << report.faults << "\n";
  if (report.controller_switches > 0) {
    out << "  controller switches " << report.controller_switches << "; hold ticks "
        << report.hold_ticks;
    for (const FallbackTicks& link : report.fallback_controllers) {
      out << "; " << link.instance << " (" << link.type << ") " << link.ticks << " ticks";
    }
    out << "\n";
  }
  if (report.phase_deadline_misses > 0) {
    out << "  feedback phases past the deadline " << report.phase_deadline_misses << "\n";
  }
  if (report.stale_reads > 0) {
    out << "  reads without fresh data " << report.stale_reads << "; longest gap "
        << report.longest_sensor_gap_s << " s\n";
  }
  if (t.jitter_us.count() > 0) {
    out << "  jitter " << us(t.jitter_us.mean()) << " us mean, " << us(t.jitter_us.max())
        << " us max\n";
  }
}

}  // namespace furrow::runtime
