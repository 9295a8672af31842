#include "cgrasp/hal/sim/ur_sim_controller.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cgrasp/hal/sim/rtde_fields.hpp"
#include "cgrasp/hal/sim/ur5_arm_model.hpp"
#include "cgrasp/hal/sim/ur5_kinematic_model.hpp"
#include "cgrasp/hal/ur/robot_status.hpp"
#include "cgrasp/hal/ur/servo_program.hpp"
#include "cgrasp/hal/ur/tcp_socket.hpp"
#include "cgrasp/lib/log.hpp"

namespace cgrasp::hal::sim {
namespace {

using lib::ErrorCode;
using lib::Result;
using lib::Status;
using ur::DataType;
using ur::PackageType;

constexpr std::size_t kBufferBytes = 2 * ur::kRtdeMaxPackageBytes;

using F = RtdeField;

// Owners of the inputs, for IN_USE: one slot per register, one per input group (a mask and
// its values are one group).
constexpr int kOwnerInt = 0;
constexpr int kOwnerDouble = kOwnerInt + kRtdeRegisters;
constexpr int kOwnerBit = kOwnerDouble + kRtdeRegisters;                                 // bits 64..127
constexpr int kOwnerBitWords = kOwnerBit + (kRtdeBitRegisters - kRtdeFirstBitRegister);  // two words
constexpr int kOwnerSlider = kOwnerBitWords + 2;
constexpr int kOwnerStandardDigital = kOwnerSlider + 1;
constexpr int kOwnerConfigurableDigital = kOwnerStandardDigital + 1;
constexpr int kOwnerAnalog = kOwnerConfigurableDigital + 1;
constexpr int kOwnerWrench = kOwnerAnalog + 1;
constexpr int kOwners = kOwnerWrench + 1;

int owner_slot(const RtdeFieldRef& v) noexcept {
  switch (v.field) {
    case F::kInputIntRegister: return kOwnerInt + v.index;
    case F::kInputDoubleRegister: return kOwnerDouble + v.index;
    case F::kInputBitRegister: return kOwnerBit + v.index - kRtdeFirstBitRegister;
    case F::kInputBitRegisters0To31: return kOwnerBitWords;
    case F::kInputBitRegisters32To63: return kOwnerBitWords + 1;
    case F::kSpeedSliderMask:
    case F::kSpeedSliderFraction: return kOwnerSlider;
    case F::kStandardDigitalOutputMask:
    case F::kStandardDigitalOutput: return kOwnerStandardDigital;
    case F::kConfigurableDigitalOutputMask:
    case F::kConfigurableDigitalOutput: return kOwnerConfigurableDigital;
    case F::kStandardAnalogOutputMask:
    case F::kStandardAnalogOutputType:
    case F::kStandardAnalogOutputRatio0:
    case F::kStandardAnalogOutputRatio1: return kOwnerAnalog;
    default: return kOwnerWrench;
  }
}

struct Recipe {
  ur::RecipeSetup setup;
  std::array<RtdeFieldRef, ur::kRtdeMaxRecipeFields> vars{};
  double period_s = 0.0;
  double next_due_s = 0.0;
};

// Recipes one client may hold of each kind; a setup past it is refused with a text message.
constexpr std::size_t kMaxRecipesPerSession = 8;

// One RTDE client slot; the buffers and recipe lists are allocated once, at start().
struct RtdeSession {
  ur::UniqueFd fd;
  int id = 0;  // 0: a free slot
  std::vector<std::uint8_t> rx = std::vector<std::uint8_t>(kBufferBytes);
  std::size_t rx_bytes = 0;
  std::vector<std::uint8_t> tx = std::vector<std::uint8_t>(kBufferBytes);
  std::size_t tx_bytes = 0;
  bool negotiated = false;
  std::uint16_t protocol = 0;  // the negotiated version, 1 or 2
  bool started = false;
  double last_rx_s = 0.0;        // robot time of the last byte received
  double last_tx_drain_s = 0.0;  // robot time the output queue was last empty or moving
  std::vector<Recipe> outputs;
  std::vector<Recipe> inputs;
  RtdeSession() {
    outputs.reserve(kMaxRecipesPerSession);
    inputs.reserve(kMaxRecipesPerSession);
  }
};

// One script connection slot; text holds max_script_bytes, allocated at start().
struct ScriptSession {
  ur::UniqueFd fd;
  std::vector<char> text;
  std::size_t bytes = 0;
  double last_rx_s = 0.0;
};

}  // namespace

struct UrSimController::Impl {
  explicit Impl(const UrSimConfig& c) : model(c.limits, c.q0_rad) {}

  ur::UniqueFd rtde_listener;
  ur::UniqueFd script_listener;
  ur::PeerFilter filter;
  std::vector<RtdeSession> sessions;   // max_rtde_clients slots
  std::vector<ScriptSession> scripts;  // max_script_clients slots
  // Replies are built here: a setup reply may list up to 2049 types (about 20 kB).
  std::vector<std::uint8_t> reply = std::vector<std::uint8_t>(ur::kRtdeMaxPackageBytes);
  std::vector<char> types_csv = std::vector<char>(ur::kRtdeMaxPackageBytes);
  int next_session_id = 1;
  std::uint8_t next_recipe_id = 1;

  Ur5KinematicModel model;
  double dt_s = 0.002;
  double time_s = 0.0;
  std::int32_t robot_mode = static_cast<std::int32_t>(ur::RobotMode::kRunning);
  std::int32_t safety_mode = static_cast<std::int32_t>(ur::SafetyMode::kNormal);
  std::uint32_t runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kStopped);
  bool silent = false;

  // The running servo program, if any.
  bool program_running = false;
  bool program_stopping = false;
  ur::ServoProgramParams program;
  std::int32_t last_seq = 0;
  int stale_cycles = 0;
  bool fresh = false;  // the sequence changed since the program started

  std::array<double, kRtdeRegisters> input_double{};
  std::array<std::int32_t, kRtdeRegisters> input_int{};
  std::array<bool, kRtdeBitRegisters> input_bit{};
  std::array<std::int32_t, kRtdeRegisters> output_int{};
  std::array<double, kRtdeRegisters> output_double{};
  std::array<bool, kRtdeBitRegisters> output_bit{};
  // Inputs as the controller keeps them (the guide's semantics: a mask selects what a value sets).
  std::uint32_t speed_slider_mask = 0;
  double speed_slider_fraction = 1.0;  // the slider itself, [0, 1]
  std::uint8_t standard_digital_out = 0;
  std::uint8_t configurable_digital_out = 0;
  std::uint8_t analog_output_voltage_bits = 0;  // bit i: output i is a voltage output (else current)
  std::array<double, 2> analog_output_ratio{};
  lib::Vector6 external_force_torque = lib::Vector6::Zero();
  double execution_time_s = 0.0;  // the last tick's work, measured
  // Which session owns each input (0 = free), for IN_USE.
  std::array<int, kOwners> owner{};

  UrSimSnapshot counters;
};

Result<std::unique_ptr<UrSimController>> UrSimController::start(const UrSimConfig& config) {
  if (!(config.control_rate_hz > 0.0 && config.control_rate_hz <= 1000.0)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "sim: control_rate_hz %g outside (0, 1000]",
                           config.control_rate_hz);
  }
  CGRASP_RETURN_IF_ERROR(validate(config.limits));
  if (config.realtime_priority < 0 || config.realtime_priority > 99) {
    return lib::make_error(ErrorCode::kInvalidArgument, "sim: realtime_priority %d outside [0, 99] (SCHED_FIFO)",
                           config.realtime_priority);
  }
  if (config.max_rtde_clients < 1 || config.max_rtde_clients > 64) {
    return lib::make_error(ErrorCode::kInvalidArgument, "sim: max_rtde_clients %d outside [1, 64]",
                           config.max_rtde_clients);
  }
  if (config.max_script_clients < 1 || config.max_script_clients > 64) {
    return lib::make_error(ErrorCode::kInvalidArgument, "sim: max_script_clients %d outside [1, 64]",
                           config.max_script_clients);
  }
  if (!(config.rtde_idle_timeout_s > 0.0) || !(config.script_idle_timeout_s > 0.0)) {
    return Status(ErrorCode::kInvalidArgument, "sim: idle timeouts must be positive");
  }
  if (config.max_script_bytes < 4096 || config.max_script_bytes > (std::size_t{1} << 24)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "sim: max_script_bytes %zu outside [4096, 16 MiB]",
                           config.max_script_bytes);
  }
  if (config.rtde_read_budget_bytes < 64 || config.rtde_read_budget_bytes > kBufferBytes ||
      config.rtde_packages_per_tick < 1) {
    return lib::make_error(ErrorCode::kInvalidArgument,
                           "sim: rtde_read_budget_bytes %zu outside [64, %zu] or rtde_packages_per_tick %d < 1",
                           config.rtde_read_budget_bytes, kBufferBytes, config.rtde_packages_per_tick);
  }
  std::unique_ptr<UrSimController> sim(new UrSimController(config));
  Impl& impl = *sim->impl_;
  CGRASP_ASSIGN_OR_RETURN(impl.filter, ur::PeerFilter::only(config.allowed_peer));
  CGRASP_ASSIGN_OR_RETURN(impl.rtde_listener, ur::tcp_listen(config.bind_address, config.rtde_port, 64));
  CGRASP_ASSIGN_OR_RETURN(impl.script_listener, ur::tcp_listen(config.bind_address, config.script_port, 64));
  impl.sessions = std::vector<RtdeSession>(static_cast<std::size_t>(config.max_rtde_clients));
  impl.scripts = std::vector<ScriptSession>(static_cast<std::size_t>(config.max_script_clients));
  for (auto& script : impl.scripts) script.text.resize(config.max_script_bytes);
  impl.counters.script_buffer_bytes = impl.scripts.size() * config.max_script_bytes;
  sim->rtde_port_ = ur::local_port(impl.rtde_listener.get());
  sim->script_port_ = ur::local_port(impl.script_listener.get());
  impl.dt_s = 1.0 / config.control_rate_hz;
  sim->running_ = true;
  sim->thread_ = std::thread([s = sim.get()] { s->run(); });
  return sim;
}

UrSimController::UrSimController(const UrSimConfig& config) : config_(config), impl_(std::make_unique<Impl>(config)) {}

UrSimController::~UrSimController() { stop(); }

void UrSimController::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  impl_->sessions.clear();
  impl_->scripts.clear();
  impl_->rtde_listener.reset();
  impl_->script_listener.reset();
}

ur::UrRtdeConfig UrSimController::backend_config() const {
  ur::UrRtdeConfig c;
  c.robot_address = config_.bind_address == "0.0.0.0" ? "127.0.0.1" : config_.bind_address;
  c.rtde_port = rtde_port_;
  c.script_port = script_port_;
  c.frequency_hz = std::min(config_.control_rate_hz, 500.0);
  c.limits = config_.limits;
  return c;
}

UrSimSnapshot UrSimController::snapshot() const {
  std::lock_guard lock(mutex_);
  UrSimSnapshot s = impl_->counters;
  s.q_rad = impl_->model.q_rad();
  s.qd_rad_s = impl_->model.qd_rad_s();
  s.robot_time_s = impl_->time_s;
  s.robot_mode = impl_->robot_mode;
  s.safety_mode = impl_->safety_mode;
  s.runtime_state = impl_->runtime_state;
  s.program_running = impl_->program_running;
  s.rtde_clients = static_cast<int>(
      std::count_if(impl_->sessions.begin(), impl_->sessions.end(), [](const RtdeSession& r) { return r.id != 0; }));
  s.script_clients = static_cast<int>(
      std::count_if(impl_->scripts.begin(), impl_->scripts.end(), [](const ScriptSession& r) { return r.fd.valid(); }));
  return s;
}

void UrSimController::inject_protective_stop() {
  std::lock_guard lock(mutex_);
  impl_->safety_mode = static_cast<std::int32_t>(ur::SafetyMode::kProtectiveStop);
  impl_->model.brake();
  // A protective stop pauses the program on a real controller.
  impl_->program_running = false;
  impl_->runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kPaused);
}

void UrSimController::inject_emergency_stop() {
  std::lock_guard lock(mutex_);
  impl_->safety_mode = static_cast<std::int32_t>(ur::SafetyMode::kRobotEmergencyStop);
  impl_->robot_mode = static_cast<std::int32_t>(ur::RobotMode::kPowerOff);
  impl_->model.brake();
  impl_->program_running = false;
  impl_->runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kStopped);
}

void UrSimController::clear_safety_stop() {
  std::lock_guard lock(mutex_);
  impl_->safety_mode = static_cast<std::int32_t>(ur::SafetyMode::kNormal);
  impl_->robot_mode = static_cast<std::int32_t>(ur::RobotMode::kRunning);
  impl_->program_running = false;
  impl_->runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kStopped);
  impl_->output_int[ur::kEchoIntRegister] = ur::kEchoProgramEnded;
}

void UrSimController::set_output_silence(bool silent) {
  std::lock_guard lock(mutex_);
  impl_->silent = silent;
}

void UrSimController::drop_rtde_connections() {
  std::lock_guard lock(mutex_);
  // Close now, not at the next tick, so a test knows when the link went; the server thread
  // erases the sessions at its next tick.
  for (auto& s : impl_->sessions) s.fd.reset();
}

namespace {

void release_inputs(UrSimController::Impl& impl, int id);
void apply_inputs(UrSimController::Impl& impl, const Recipe& recipe, ur::DataPackageReader& r);

// Queues one package on a session (dropped when the client does not read: UR skips too).
void queue(RtdeSession& s, std::span<const std::uint8_t> package, std::uint64_t* dropped = nullptr) {
  if (s.tx_bytes + package.size() > s.tx.size()) {
    if (dropped != nullptr) ++*dropped;
    return;
  }
  std::memcpy(s.tx.data() + s.tx_bytes, package.data(), package.size());
  s.tx_bytes += package.size();
}

// A v2 text message (level, "cgrasp-ursim" as source) queued on a session.
void queue_message(UrSimController::Impl& impl, RtdeSession& s, ur::MessageLevel level, const char* format, ...)
    __attribute__((format(printf, 4, 5)));
void queue_message(UrSimController::Impl& impl, RtdeSession& s, ur::MessageLevel level, const char* format, ...) {
  char text[256];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  const std::string_view message(text, static_cast<std::size_t>(std::clamp(n, 0, 255)));
  const auto bytes = s.protocol == ur::kRtdeProtocolVersion1
                         ? ur::encode_text_message_v1(impl.reply, message, level)
                         : ur::encode_text_message(impl.reply, message, "cgrasp-ursim", level);
  if (bytes.ok()) queue(s, {impl.reply.data(), bytes.value()});
}

}  // namespace

namespace {

// What a setup request ('O' or 'I') asks for, before any check.
struct SetupRequest {
  bool outputs = false;
  bool v1 = false;
  const char* kind = "input";
  double frequency_hz = 0.0;
  std::string_view names;
};

}  // namespace

static SetupRequest read_setup_request(const UrSimConfig& config, const RtdeSession& s, const ur::Package& p) {
  SetupRequest request;
  request.outputs = p.type == PackageType::kSetupOutputs;
  request.kind = request.outputs ? "output" : "input";
  request.v1 = s.protocol == ur::kRtdeProtocolVersion1;
  const std::string_view payload_names{reinterpret_cast<const char*>(p.payload.data()), p.payload.size()};
  if (request.outputs && request.v1) {
    // Version 1 has no frequency: outputs at the CB3's 125 Hz (the control rate if lower).
    request.frequency_hz = std::min(125.0, config.control_rate_hz);
    request.names = payload_names;
  } else if (request.outputs) {
    const auto r = ur::parse_setup_outputs_request(p.payload);
    if (r.ok()) {
      request.frequency_hz = r->frequency_hz;
      request.names = r->names_csv;
    }
  } else {
    request.names = payload_names;
  }
  return request;
}

// The session-level conditions of a setup, each failure told to the client; true when all hold.
static bool setup_allowed(UrSimController::Impl& impl, const UrSimConfig& config, RtdeSession& s,
                          const SetupRequest& request, const std::vector<Recipe>& recipes, bool replaces) {
  bool valid = true;
  if (!s.negotiated) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s setup before the protocol version request ('V')",
                  request.kind);
    valid = false;
  }
  if (s.started) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s setup refused while synchronisation runs: pause first",
                  request.kind);
    valid = false;
  }
  if (!replaces && recipes.size() == kMaxRecipesPerSession) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s setup refused: this client already holds %zu %s recipes",
                  request.kind, kMaxRecipesPerSession, request.kind);
    valid = false;
  }
  if (request.outputs && !(request.frequency_hz > 0.0 && request.frequency_hz <= config.control_rate_hz)) {
    queue_message(impl, s, ur::MessageLevel::kError, "output frequency %g Hz outside (0, %g]", request.frequency_hz,
                  config.control_rate_hz);
    valid = false;
  }
  return valid;
}

// The request's names looked up: their types in impl.types_csv (csv_bytes long), the fields
// found in the recipe; each refusal (unknown names, inputs in use, too many fields) is told to
// the client. True when the recipe can be granted as far as its names go.
static bool type_recipe_names(UrSimController::Impl& impl, const UrSimConfig& config, RtdeSession& s,
                              const SetupRequest& request, Recipe& recipe, std::size_t& csv_bytes) {
  // Names of at most 2048 bytes are at most 2049 items of at most 13 type characters and a comma.
  csv_bytes = 0;
  std::size_t unknown = 0;
  std::size_t in_use = 0;
  std::string_view first_unknown;
  std::string_view first_in_use;
  ur::for_each_csv_item(request.names, [&](std::string_view name) {
    RtdeFieldRef v = request.outputs ? find_rtde_output(name, config.profile) : find_rtde_input(name, config.profile);
    if (!request.outputs && v.found()) {
      const int owner = impl.owner[owner_slot(v)];
      if (owner != 0 && owner != s.id) v.type = DataType::kInUse;
    }
    const std::string_view type = ur::to_string(v.type);
    if (csv_bytes != 0) impl.types_csv[csv_bytes++] = ',';
    std::memcpy(impl.types_csv.data() + csv_bytes, type.data(), type.size());
    csv_bytes += type.size();
    if (v.type == DataType::kNotFound) {
      if (unknown++ == 0) first_unknown = name;
      return;
    }
    if (v.type == DataType::kInUse) {
      if (in_use++ == 0) first_in_use = name;
      return;
    }
    if (recipe.setup.field_count < ur::kRtdeMaxRecipeFields) {
      recipe.vars[recipe.setup.field_count] = v;
      recipe.setup.types[recipe.setup.field_count] = v.type;
    }
    ++recipe.setup.field_count;
  });
  bool valid = true;
  if (unknown > 0) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s recipe refused: %zu unknown name(s), the first '%.*s'",
                  request.kind, unknown, static_cast<int>(std::min<std::size_t>(first_unknown.size(), 64)),
                  first_unknown.data());
    valid = false;
  }
  if (in_use > 0) {
    queue_message(impl, s, ur::MessageLevel::kError,
                  "input recipe refused: %zu input(s) held by another client, the "
                  "first '%.*s'",
                  in_use, static_cast<int>(std::min<std::size_t>(first_in_use.size(), 64)), first_in_use.data());
    valid = false;
  }
  if (recipe.setup.field_count > ur::kRtdeMaxRecipeFields) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s recipe of %zu fields: at most %zu are allowed", request.kind,
                  recipe.setup.field_count, ur::kRtdeMaxRecipeFields);
    valid = false;
  }
  return valid;
}

// A granted recipe gets the next id (1..255, wrapping) and, for inputs, owns its fields.
static std::uint8_t grant_recipe(UrSimController::Impl& impl, RtdeSession& s, const SetupRequest& request,
                                 Recipe& recipe, std::vector<Recipe>& recipes, bool replaces) {
  const std::uint8_t id = impl.next_recipe_id;
  impl.next_recipe_id = impl.next_recipe_id == 255 ? 1 : impl.next_recipe_id + 1;
  recipe.setup.recipe_id = id;
  if (replaces) recipes.clear();
  if (request.outputs) {
    recipe.period_s = 1.0 / request.frequency_hz;
  } else {
    for (std::size_t i = 0; i < recipe.setup.field_count; ++i) impl.owner[owner_slot(recipe.vars[i])] = s.id;
  }
  recipes.push_back(recipe);
  return id;
}

// A setup request ('O' or 'I'): the reply lists every name's type; the recipe gets an id only
// when every name is known (and, for inputs, free) and the request is otherwise valid.
static void handle_setup(UrSimController::Impl& impl, const UrSimConfig& config, RtdeSession& s, const ur::Package& p) {
  const SetupRequest request = read_setup_request(config, s, p);
  auto reply = [&](std::uint8_t id, std::string_view types) {
    const auto n = request.outputs && request.v1 ? ur::encode_setup_outputs_reply_v1(impl.reply, types)
                                                 : ur::encode_setup_reply(impl.reply, p.type, id, types);
    if (n.ok()) queue(s, {impl.reply.data(), n.value()});
  };
  if (request.outputs && !request.v1 && p.payload.size() < 8) {
    queue_message(impl, s, ur::MessageLevel::kError, "setup outputs of %zu bytes: the frequency (8 bytes) is missing",
                  p.payload.size());
    return reply(0, {});
  }
  if (request.names.size() > ur::kRtdeMaxSetupNameBytes) {
    queue_message(impl, s, ur::MessageLevel::kError, "%s recipe of %zu bytes of names: at most %zu are allowed",
                  request.kind, request.names.size(), ur::kRtdeMaxSetupNameBytes);
    return reply(0, {});
  }
  std::vector<Recipe>& recipes = request.outputs ? s.outputs : s.inputs;
  const bool replaces = request.outputs && request.v1;  // version 1 has one output recipe: a setup replaces it
  const bool allowed = setup_allowed(impl, config, s, request, recipes, replaces);
  Recipe recipe;
  std::size_t csv_bytes = 0;
  const bool typed = type_recipe_names(impl, config, s, request, recipe, csv_bytes);
  const std::uint8_t id = allowed && typed ? grant_recipe(impl, s, request, recipe, recipes, replaces) : 0;
  reply(id, {impl.types_csv.data(), csv_bytes});
}

static void handle_version_request(UrSimController::Impl& impl, RtdeSession& s, const ur::Package& p) {
  const auto v = ur::parse_request_protocol_version(p.payload);
  const bool known = v.ok() && (v.value() == ur::kRtdeProtocolVersion || v.value() == ur::kRtdeProtocolVersion1);
  const bool ok = known && !s.started;
  if (!known) {
    queue_message(impl, s, ur::MessageLevel::kError, "protocol version %d not supported: 1 or 2",
                  v.ok() ? static_cast<int>(v.value()) : -1);
  } else if (!ok) {
    queue_message(impl, s, ur::MessageLevel::kError, "protocol version change refused while synchronisation runs");
  } else {
    s.protocol = v.value();
    s.negotiated = true;
  }
  const auto n = ur::encode_protocol_version_reply(impl.reply, ok);
  if (n.ok()) queue(s, {impl.reply.data(), n.value()});
}

static void handle_start(UrSimController::Impl& impl, RtdeSession& s) {
  const bool ok = s.negotiated && (!s.outputs.empty() || !s.inputs.empty());
  if (!s.negotiated) {
    queue_message(impl, s, ur::MessageLevel::kError, "start before the protocol version request ('V')");
  } else if (!ok) {
    queue_message(impl, s, ur::MessageLevel::kError, "start refused: no output or input recipe is set up");
  }
  if (ok && !s.started) {
    // The first package goes out at this tick's publish, after the robot steps.
    for (auto& r : s.outputs) r.next_due_s = impl.time_s + impl.dt_s;
  }
  s.started = s.started || ok;
  const auto n = ur::encode_accepted_reply(impl.reply, PackageType::kStart, ok);
  if (n.ok()) queue(s, {impl.reply.data(), n.value()});
}

// An input data package; false when it is malformed and the session must be closed.
static bool handle_input_package(UrSimController::Impl& impl, RtdeSession& s, const ur::Package& p) {
  if (!s.started) {
    queue_message(impl, s, ur::MessageLevel::kWarning, "input data package while not synchronising: ignored");
    return true;
  }
  const auto it = p.payload.empty() ? s.inputs.end()
                                    : std::find_if(s.inputs.begin(), s.inputs.end(),
                                                   [&](const Recipe& r) { return r.setup.recipe_id == p.payload[0]; });
  if (it == s.inputs.end()) {
    queue_message(impl, s, ur::MessageLevel::kWarning, "input data package for recipe %d, not one of this client's",
                  p.payload.empty() ? -1 : p.payload[0]);
    return true;
  }
  ur::DataPackageReader r(p.payload, it->setup);
  if (!r.status().ok()) {
    queue_message(impl, s, ur::MessageLevel::kError,
                  "closing: input data package of %zu bytes for recipe %u, "
                  "it needs %zu",
                  p.payload.size(), it->setup.recipe_id, 1 + it->setup.payload_bytes());
    return false;
  }
  apply_inputs(impl, *it, r);
  ++impl.counters.input_packages_applied;
  return true;
}

// The server side of one RTDE request. Returns false when the session must be closed.
static bool handle_rtde(UrSimController::Impl& impl, const UrSimConfig& config, RtdeSession& s, const ur::Package& p) {
  std::span<std::uint8_t> out = impl.reply;
  auto send = [&](const Result<std::size_t>& n) {
    if (n.ok()) queue(s, {out.data(), n.value()});
  };
  switch (p.type) {
    case PackageType::kRequestProtocolVersion: handle_version_request(impl, s, p); return true;
    case PackageType::kGetUrControlVersion: send(ur::encode_urcontrol_version_reply(out, config.version)); return true;
    case PackageType::kSetupOutputs:
    case PackageType::kSetupInputs: handle_setup(impl, config, s, p); return true;
    case PackageType::kStart: handle_start(impl, s); return true;
    case PackageType::kPause:
      s.started = false;
      send(ur::encode_accepted_reply(out, PackageType::kPause, true));
      return true;
    case PackageType::kDataPackage: return handle_input_package(impl, s, p);
    case PackageType::kTextMessage: {
      const auto m = s.protocol == ur::kRtdeProtocolVersion1 ? ur::parse_text_message_v1(p.payload)
                                                             : ur::parse_text_message(p.payload);
      if (m.ok()) {
        CGRASP_LOG_INFO("sim", "client %d says: %.*s", s.id, static_cast<int>(m->message.size()), m->message.data());
      }
      return true;
    }
  }
  return true;  // unknown package types are skipped, as the protocol allows
}

namespace {

void release_inputs(UrSimController::Impl& impl, int id) {
  for (auto& o : impl.owner) o = o == id ? 0 : o;
}

// Bits of a 64-bit word from 64 bools.
std::uint32_t word_of(const std::array<bool, kRtdeBitRegisters>& bits, int first) noexcept {
  std::uint32_t w = 0;
  for (int i = 0; i < 32; ++i) w |= bits[first + i] ? (1u << i) : 0u;
  return w;
}

void set_word(std::array<bool, kRtdeBitRegisters>& bits, int first, std::uint32_t w) noexcept {
  for (int i = 0; i < 32; ++i) bits[first + i] = ((w >> i) & 1u) != 0;
}

// One input data package applied the guide's way: registers take their values; a mask says
// which outputs (or whether the slider) a value sets; a non-finite or out-of-range fraction or
// ratio is ignored (counted), never stored.
void apply_inputs(UrSimController::Impl& impl, const Recipe& recipe, ur::DataPackageReader& r) {
  std::uint8_t std_mask = 0, std_value = 0, conf_mask = 0, conf_value = 0;
  std::uint8_t analog_mask = 0, analog_type = impl.analog_output_voltage_bits;
  std::array<double, 2> ratio = impl.analog_output_ratio;
  std::uint32_t slider_mask = impl.speed_slider_mask;
  double slider = impl.speed_slider_fraction;
  bool slider_sent = false;
  for (std::size_t i = 0; i < recipe.setup.field_count; ++i) {
    const RtdeFieldRef& v = recipe.vars[i];
    switch (v.field) {
      case F::kInputDoubleRegister: impl.input_double[v.index] = r.get_double(i); break;
      case F::kInputIntRegister: impl.input_int[v.index] = r.get_int32(i); break;
      case F::kInputBitRegister: impl.input_bit[v.index] = r.get_bool(i); break;
      case F::kInputBitRegisters0To31: set_word(impl.input_bit, 0, r.get_uint32(i)); break;
      case F::kInputBitRegisters32To63: set_word(impl.input_bit, 32, r.get_uint32(i)); break;
      case F::kSpeedSliderMask: slider_mask = r.get_uint32(i); break;
      case F::kSpeedSliderFraction:
        slider = r.get_double(i);
        slider_sent = true;
        break;
      case F::kStandardDigitalOutputMask: std_mask = r.get_uint8(i); break;
      case F::kStandardDigitalOutput: std_value = r.get_uint8(i); break;
      case F::kConfigurableDigitalOutputMask: conf_mask = r.get_uint8(i); break;
      case F::kConfigurableDigitalOutput: conf_value = r.get_uint8(i); break;
      case F::kStandardAnalogOutputMask: analog_mask = r.get_uint8(i); break;
      case F::kStandardAnalogOutputType: analog_type = r.get_uint8(i); break;
      case F::kStandardAnalogOutputRatio0: ratio[0] = r.get_double(i); break;
      case F::kStandardAnalogOutputRatio1: ratio[1] = r.get_double(i); break;
      case F::kExternalForceTorque: {
        const lib::Vector6 w = r.get_vector6d(i);
        if (w.allFinite()) {
          impl.external_force_torque = w;
        } else {
          ++impl.counters.inputs_ignored;
        }
        break;
      }
      default: break;
    }
  }
  impl.speed_slider_mask = slider_mask;
  if ((slider_mask & 1u) != 0 && slider_sent) {
    if (std::isfinite(slider) && slider >= 0.0 && slider <= 1.0) {
      impl.speed_slider_fraction = slider;
    } else {
      ++impl.counters.inputs_ignored;
    }
  }
  impl.standard_digital_out =
      static_cast<std::uint8_t>((impl.standard_digital_out & ~std_mask) | (std_value & std_mask));
  impl.configurable_digital_out =
      static_cast<std::uint8_t>((impl.configurable_digital_out & ~conf_mask) | (conf_value & conf_mask));
  for (int k = 0; k < 2; ++k) {
    if ((analog_mask & (1u << k)) == 0) continue;
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << k);
    impl.analog_output_voltage_bits =
        static_cast<std::uint8_t>((impl.analog_output_voltage_bits & ~bit) | (analog_type & bit));
    if (std::isfinite(ratio[k]) && ratio[k] >= 0.0 && ratio[k] <= 1.0) {
      impl.analog_output_ratio[k] = ratio[k];
    } else {
      ++impl.counters.inputs_ignored;
    }
  }
}

// Constants and the simple models behind the fields the kinematic model does not give
// (docs/ur-rtde.md lists them).
constexpr std::array<double, 6> kTorqueConstantNm_A{13.5, 13.5, 13.5, 9.3, 9.3, 9.3};  // joint torque per motor ampere
constexpr std::array<double, 6> kJointInertiaKgm2{2.0, 2.0, 0.6, 0.05, 0.05, 0.02};    // about each axis, typical pose
constexpr double kJointTemperatureC = 35.0;
constexpr double kToolTemperatureC = 32.0;
constexpr double kMainVoltageV = 48.0;
constexpr double kRobotVoltageV = 48.0;
constexpr double kIdleRobotCurrentA = 0.7;  // electronics, brakes released
constexpr double kArmMassKg = 18.4;         // UR5, for the momentum
constexpr double kGravityM_s2 = 9.81;
constexpr double kDeviationLimitRad = 0.1;  // the reference for joint_position_deviation_ratio
constexpr std::int32_t kJointRunningMode = 253;
constexpr std::int32_t kJointPowerOffMode = 239;

lib::Vector6 moment_nm(const Ur5KinematicModel& m) noexcept {
  lib::Vector6 tau = ur5_holding_torque_nm(m.q_rad());
  for (int j = 0; j < 6; ++j) tau[j] += kJointInertiaKgm2[j] * m.qdd_rad_s2()[j];
  return tau;
}

lib::Vector6 current_a(const Ur5KinematicModel& m, bool powered) noexcept {
  lib::Vector6 i = moment_nm(m);
  for (int j = 0; j < 6; ++j) i[j] = powered ? i[j] / kTorqueConstantNm_A[j] : 0.0;
  return i;
}

std::uint32_t safety_status_bits(std::int32_t safety_mode) noexcept {
  // bit 0 normal, 1 reduced, 2 protective stopped, 3 recovery, 4 safeguard stopped, 5 system
  // emergency stopped, 6 robot emergency stopped, 7 emergency stopped, 8 violation, 9 fault,
  // 10 stopped due to safety.
  switch (static_cast<ur::SafetyMode>(safety_mode)) {
    case ur::SafetyMode::kNormal: return 1u << 0;
    case ur::SafetyMode::kReduced: return 1u << 1;
    case ur::SafetyMode::kProtectiveStop: return (1u << 2) | (1u << 10);
    case ur::SafetyMode::kRecovery: return 1u << 3;
    case ur::SafetyMode::kSafeguardStop:
    case ur::SafetyMode::kAutomaticModeSafeguardStop:
    case ur::SafetyMode::kSystemThreePositionEnablingStop: return (1u << 4) | (1u << 10);
    case ur::SafetyMode::kSystemEmergencyStop: return (1u << 5) | (1u << 7) | (1u << 10);
    case ur::SafetyMode::kRobotEmergencyStop: return (1u << 6) | (1u << 7) | (1u << 10);
    case ur::SafetyMode::kViolation: return (1u << 8) | (1u << 10);
    case ur::SafetyMode::kFault: return (1u << 9) | (1u << 10);
    default: return 0;
  }
}

// One flat case per RTDE output field: split up, the switch would lose the compiler's check
// that every field is handled.
void put_field(ur::DataPackageWriter& w, const UrSimController::Impl& impl, const RtdeFieldRef& v) {
  const Ur5KinematicModel& m = impl.model;
  const bool powered = impl.robot_mode != static_cast<std::int32_t>(ur::RobotMode::kPowerOff);
  const double fraction = impl.speed_slider_fraction;
  switch (v.field) {
    case F::kTimestamp: w.put_double(impl.time_s); break;
    case F::kTargetQ: w.put_vector6d(m.q_target_rad()); break;
    case F::kTargetQd: w.put_vector6d(m.qd_rad_s()); break;
    case F::kTargetQdd: w.put_vector6d(m.qdd_rad_s2()); break;
    case F::kTargetCurrent:
    case F::kActualCurrent:
    case F::kJointControlOutput: w.put_vector6d(current_a(m, powered)); break;
    case F::kTargetMoment: w.put_vector6d(powered ? moment_nm(m) : lib::Vector6::Zero()); break;
    case F::kActualQ: w.put_vector6d(m.q_rad()); break;
    case F::kActualQd: w.put_vector6d(m.qd_rad_s()); break;
    case F::kActualTcpPose: w.put_vector6d(ur5_tcp_pose(m.q_rad())); break;
    case F::kActualTcpSpeed: w.put_vector6d(ur5_tcp_speed(m.q_rad(), m.qd_rad_s())); break;
    case F::kActualTcpForce:
    case F::kFtRawWrench: w.put_vector6d(impl.external_force_torque); break;
    case F::kTargetTcpPose: w.put_vector6d(ur5_tcp_pose(m.q_target_rad())); break;
    case F::kTargetTcpSpeed: w.put_vector6d(ur5_tcp_speed(m.q_target_rad(), m.qd_rad_s())); break;
    case F::kActualDigitalInputBits: w.put_uint64(0); break;
    case F::kJointTemperatures: w.put_vector6d(lib::Vector6::Constant(kJointTemperatureC)); break;
    case F::kActualExecutionTime: w.put_double(impl.execution_time_s * 1e3); break;  // ms, as UR reports
    case F::kRobotMode: w.put_int32(impl.robot_mode); break;
    case F::kJointMode: {
      std::array<std::int32_t, 6> modes{};
      modes.fill(powered ? kJointRunningMode : kJointPowerOffMode);
      w.put_vector6_int32(modes);
      break;
    }
    case F::kSafetyMode:
    case F::kSafetyStatus: w.put_int32(impl.safety_mode); break;
    case F::kActualToolAccelerometer:
      // A still tool's accelerometer reads the reaction to gravity, in the tool frame.
      w.put_vector3d(ur5_tcp_rotation(m.q_rad()).transpose() * lib::Vector3(0.0, 0.0, kGravityM_s2));
      break;
    case F::kSpeedScaling:
    case F::kTargetSpeedFraction: w.put_double(fraction); break;
    case F::kActualMomentum:
      w.put_double(kArmMassKg * 0.5 * ur5_tcp_speed(m.q_rad(), m.qd_rad_s()).head<3>().norm());
      break;
    case F::kActualMainVoltage: w.put_double(kMainVoltageV); break;
    case F::kActualRobotVoltage: w.put_double(powered ? kRobotVoltageV : 0.0); break;
    case F::kActualRobotCurrent: {
      const lib::Vector6 i = current_a(m, powered);
      w.put_double(powered ? kIdleRobotCurrentA + 0.1 * i.cwiseAbs().sum() : 0.0);
      break;
    }
    case F::kActualJointVoltage: w.put_vector6d(lib::Vector6::Constant(powered ? kRobotVoltageV : 0.0)); break;
    case F::kActualDigitalOutputBits:
      w.put_uint64(static_cast<std::uint64_t>(impl.standard_digital_out) |
                   (static_cast<std::uint64_t>(impl.configurable_digital_out) << 8));
      break;
    case F::kRuntimeState: w.put_uint32(impl.runtime_state); break;
    case F::kElbowPosition: w.put_vector3d(ur5_elbow_position(m.q_rad())); break;
    case F::kElbowVelocity: w.put_vector3d(ur5_elbow_velocity(m.q_rad(), m.qd_rad_s())); break;
    case F::kRobotStatusBits: w.put_uint32((powered ? 1u : 0u) | (impl.program_running ? 2u : 0u)); break;
    case F::kSafetyStatusBits: w.put_uint32(safety_status_bits(impl.safety_mode)); break;
    case F::kAnalogIoTypes: w.put_uint32(static_cast<std::uint32_t>(impl.analog_output_voltage_bits & 3u) << 2); break;
    case F::kStandardAnalogInput0:
    case F::kStandardAnalogInput1: w.put_double(0.0); break;
    case F::kStandardAnalogOutput0:
    case F::kStandardAnalogOutput1: {
      // A ratio of the range: 0..10 V for a voltage output, 4..20 mA for a current output.
      const int k = v.field == F::kStandardAnalogOutput0 ? 0 : 1;
      const double r = impl.analog_output_ratio[k];
      w.put_double((impl.analog_output_voltage_bits & (1u << k)) != 0 ? 10.0 * r : 0.004 + 0.016 * r);
      break;
    }
    case F::kIoCurrent: w.put_double(0.0); break;
    case F::kEuromap67InputBits:
    case F::kEuromap67OutputBits: w.put_uint32(0); break;
    case F::kEuromap6724VVoltage:
    case F::kEuromap6724VCurrent: w.put_double(0.0); break;
    case F::kToolMode:
    case F::kToolAnalogInputTypes: w.put_uint32(0); break;
    case F::kToolAnalogInput0:
    case F::kToolAnalogInput1: w.put_double(0.0); break;
    case F::kToolOutputVoltage: w.put_int32(0); break;
    case F::kToolOutputCurrent: w.put_double(0.0); break;
    case F::kToolTemperature: w.put_double(kToolTemperatureC); break;
    case F::kTcpForceScalar: w.put_double(impl.external_force_torque.head<3>().norm()); break;
    case F::kToolOutputMode:
    case F::kToolDigitalOutput0Mode:
    case F::kToolDigitalOutput1Mode: w.put_uint8(0); break;
    case F::kPayload: w.put_double(0.0); break;
    case F::kPayloadCog: w.put_vector3d(lib::Vector3::Zero()); break;
    case F::kPayloadInertia: w.put_vector6d(lib::Vector6::Zero()); break;
    case F::kScriptControlLine: w.put_uint32(0); break;
    case F::kJointPositionDeviationRatio:
      w.put_double((m.q_target_rad() - m.q_rad()).cwiseAbs().maxCoeff() / kDeviationLimitRad);
      break;
    case F::kCollisionDetectionRatio: w.put_double(0.0); break;
    case F::kOutputBitRegisters0To31: w.put_uint32(word_of(impl.output_bit, 0)); break;
    case F::kOutputBitRegisters32To63: w.put_uint32(word_of(impl.output_bit, 32)); break;
    case F::kOutputBitRegister: w.put_bool(impl.output_bit[v.index]); break;
    case F::kOutputIntRegister: w.put_int32(impl.output_int[v.index]); break;
    case F::kOutputDoubleRegister: w.put_double(impl.output_double[v.index]); break;
    case F::kInputBitRegisters0To31: w.put_uint32(word_of(impl.input_bit, 0)); break;
    case F::kInputBitRegisters32To63: w.put_uint32(word_of(impl.input_bit, 32)); break;
    case F::kInputBitRegister: w.put_bool(impl.input_bit[v.index]); break;
    case F::kInputIntRegister: w.put_int32(impl.input_int[v.index]); break;
    case F::kInputDoubleRegister: w.put_double(impl.input_double[v.index]); break;
    case F::kSpeedSliderMask:
    case F::kSpeedSliderFraction:
    case F::kStandardDigitalOutputMask:
    case F::kStandardDigitalOutput:
    case F::kConfigurableDigitalOutputMask:
    case F::kConfigurableDigitalOutput:
    case F::kStandardAnalogOutputMask:
    case F::kStandardAnalogOutputType:
    case F::kStandardAnalogOutputRatio0:
    case F::kStandardAnalogOutputRatio1:
    case F::kExternalForceTorque: break;  // inputs only: find_rtde_output never returns them
  }
}

// A protective stop raised by the controller itself, as the robot does for a servo target it
// cannot follow: the arm brakes, the program pauses, clients see PROTECTIVE_STOP.
void protective_stop(UrSimController::Impl& impl, const char* why) {
  impl.safety_mode = static_cast<std::int32_t>(ur::SafetyMode::kProtectiveStop);
  impl.model.brake();
  impl.program_running = false;
  impl.program_stopping = false;
  impl.runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kPaused);
  ++impl.counters.protective_stops;
  CGRASP_LOG_WARN("sim", "protective stop: %s", why);
}

// One period of the robot: the servo program's semantics, or standing / stopping.
void step_robot(UrSimController::Impl& impl) {
  const bool safety_ok = impl.safety_mode == static_cast<std::int32_t>(ur::SafetyMode::kNormal) ||
                         impl.safety_mode == static_cast<std::int32_t>(ur::SafetyMode::kReduced);
  if (!safety_ok) {
    impl.model.brake();
    return;
  }
  if (impl.program_running && !impl.program_stopping) {
    const std::int32_t cmd = impl.input_int[ur::kCommandIntRegister];
    const std::int32_t seq = impl.input_int[ur::kSequenceIntRegister];
    if (cmd == ur::kCommandStop) {
      impl.program_stopping = true;
    } else if (seq == impl.last_seq) {
      if (++impl.stale_cycles >= impl.program.keepalive_cycles) {
        CGRASP_LOG_WARN("sim", "servo program: keepalive lost for %d cycles, stopping", impl.stale_cycles);
        impl.program_stopping = true;
      }
    } else {
      impl.stale_cycles = 0;
      impl.last_seq = seq;
      impl.fresh = true;
    }
    if (!impl.program_stopping) {
      impl.output_int[ur::kEchoIntRegister] = seq;
      if (impl.fresh && cmd == ur::kCommandServo) {
        lib::Vector6 q;
        for (int j = 0; j < kArmJoints; ++j) q[j] = impl.input_double[ur::kTargetDoubleRegister0 + j];
        const JointLimits& limits = impl.model.limits();
        if (!q.allFinite()) return protective_stop(impl, "servo target is not finite");
        if ((q.array() < limits.position_min_rad.array()).any() ||
            (q.array() > limits.position_max_rad.array()).any()) {
          return protective_stop(impl, "servo target outside the joint position range");
        }
        impl.model.step_servo(q, impl.dt_s);
        return;
      }
    }
  }
  const double decel = impl.program_running ? impl.program.stop_deceleration_rad_s2 : 4.0;
  if (impl.model.moving()) impl.model.step_stop(decel, impl.dt_s);
  if (impl.program_stopping && !impl.model.moving()) {
    impl.program_stopping = false;
    impl.program_running = false;
    impl.output_int[ur::kEchoIntRegister] = ur::kEchoProgramEnded;
    impl.runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kStopped);
    CGRASP_LOG_INFO("sim", "servo program ended");
  }
}

void run_script(UrSimController::Impl& impl, std::string_view text) {
  auto params = ur::parse_servo_program(text);
  const bool safety_ok = impl.safety_mode == static_cast<std::int32_t>(ur::SafetyMode::kNormal);
  if (!params.ok() || !safety_ok) {
    ++impl.counters.scripts_refused;
    CGRASP_LOG_WARN("sim", "script refused: %s",
                    params.ok() ? "robot not in normal safety mode" : std::string(params.status().message()).c_str());
    return;
  }
  // A new program replaces a running one, as on the robot.
  impl.program = params.value();
  impl.program_running = true;
  impl.program_stopping = false;
  impl.last_seq = impl.input_int[ur::kSequenceIntRegister];
  impl.stale_cycles = 0;
  impl.fresh = false;
  impl.runtime_state = static_cast<std::uint32_t>(ur::RuntimeState::kPlaying);
  ++impl.counters.scripts_accepted;
  CGRASP_LOG_INFO("sim", "servo program started (period %.4f s, keepalive %d cycles)", impl.program.period_s,
                  impl.program.keepalive_cycles);
}

void close_session(UrSimController::Impl& impl, RtdeSession& s) {
  release_inputs(impl, s.id);
  s.fd.reset();
  s.id = 0;
  s.rx_bytes = 0;
  s.tx_bytes = 0;
  s.negotiated = false;
  s.protocol = 0;
  s.started = false;
  s.outputs.clear();  // keeps the reserved capacity
  s.inputs.clear();
}

// Sends what the queue holds now, then closes (a goodbye text message, best effort).
void flush_and_close(UrSimController::Impl& impl, RtdeSession& s) {
  if (s.tx_bytes > 0) (void)ur::send_some(s.fd.get(), {s.tx.data(), s.tx_bytes});  // closing anyway
  close_session(impl, s);
}

void accept_all(UrSimController::Impl& impl) {
  while (true) {
    auto c = ur::accept_filtered(impl.rtde_listener.get(), impl.filter);
    if (!c.ok()) {
      if (c.status().code() == ErrorCode::kUnavailable) break;
      ++impl.counters.refused_connections;
      CGRASP_LOG_WARN("sim", "rtde: %s", std::string(c.status().message()).c_str());
      continue;
    }
    const auto slot =
        std::find_if(impl.sessions.begin(), impl.sessions.end(), [](const RtdeSession& s) { return s.id == 0; });
    if (slot == impl.sessions.end()) {
      ++impl.counters.refused_connections;
      char text[96];
      const int n = std::snprintf(text, sizeof text, "connection refused: %zu RTDE clients are connected, the maximum",
                                  impl.sessions.size());
      std::array<std::uint8_t, 128> out{};
      if (auto bytes = ur::encode_text_message(out, {text, static_cast<std::size_t>(std::clamp(n, 0, 95))},
                                               "cgrasp-ursim", ur::MessageLevel::kError);
          bytes.ok()) {
        (void)ur::send_some(c.value().get(), {out.data(), bytes.value()});  // closing anyway
      }
      continue;  // closing c refuses it
    }
    slot->fd = std::move(c).value();
    slot->id = impl.next_session_id++;
    slot->last_rx_s = impl.time_s;
    slot->last_tx_drain_s = impl.time_s;
  }
  while (true) {
    auto c = ur::accept_filtered(impl.script_listener.get(), impl.filter);
    if (!c.ok()) {
      if (c.status().code() == ErrorCode::kUnavailable) break;
      ++impl.counters.refused_connections;
      CGRASP_LOG_WARN("sim", "script: %s", std::string(c.status().message()).c_str());
      continue;
    }
    const auto slot =
        std::find_if(impl.scripts.begin(), impl.scripts.end(), [](const ScriptSession& s) { return !s.fd.valid(); });
    if (slot == impl.scripts.end()) {
      ++impl.counters.refused_connections;
      continue;  // the secondary interface has no message for it: closing refuses it
    }
    slot->fd = std::move(c).value();
    slot->bytes = 0;
    slot->last_rx_s = impl.time_s;
  }
}

void serve_scripts(UrSimController::Impl& impl, const UrSimConfig& config) {
  for (ScriptSession& script : impl.scripts) {
    if (!script.fd.valid()) continue;
    bool closed = false;
    bool oversized = false;
    // One read per tick into the slot; once it is full, one probe byte tells an oversized script.
    const std::size_t room = script.text.size() - script.bytes;
    std::uint8_t probe = 0;
    const std::span<std::uint8_t> into =
        room > 0 ? std::span<std::uint8_t>(reinterpret_cast<std::uint8_t*>(script.text.data()) + script.bytes, room)
                 : std::span<std::uint8_t>(&probe, 1);
    auto n = ur::receive_some(script.fd.get(), into);
    if (!n.ok()) {
      closed = true;
    } else if (n.value() > 0) {
      script.last_rx_s = impl.time_s;
      if (room > 0) {
        script.bytes += n.value();
      } else {
        oversized = true;
      }
    }
    const std::string_view text(script.text.data(), script.bytes);
    // A program is complete at its top-level "end" line or when the sender closes.
    const bool complete = text.ends_with("\nend\n");
    const bool idle = impl.time_s - script.last_rx_s > config.script_idle_timeout_s;
    if (oversized) {
      ++impl.counters.scripts_refused;
      CGRASP_LOG_WARN("sim", "script refused: longer than %zu bytes", config.max_script_bytes);
    } else if (idle && !complete) {
      ++impl.counters.idle_closed;
      if (!text.empty()) ++impl.counters.scripts_refused;
      CGRASP_LOG_WARN("sim", "script connection closed: no byte for %.1f s", config.script_idle_timeout_s);
    } else if (complete || closed) {
      if (!text.empty()) run_script(impl, text);
    } else {
      continue;
    }
    script.fd.reset();
    script.bytes = 0;
  }
}

// Takes in every client's requests and input packages (before the robot steps, so a target
// sent before a program starts is in the registers when it first reads them). Per client at
// most rtde_read_budget_bytes are read and rtde_packages_per_tick handled: one client cannot
// hold the tick, whatever it sends.
void receive_rtde(UrSimController::Impl& impl, const UrSimConfig& config) {
  for (RtdeSession& s : impl.sessions) {
    if (s.id == 0) continue;
    bool keep = s.fd.valid();
    std::size_t budget = config.rtde_read_budget_bytes;
    while (keep && budget > 0 && s.rx_bytes < s.rx.size()) {
      const std::size_t want = std::min(budget, s.rx.size() - s.rx_bytes);
      auto n = ur::receive_some(s.fd.get(), {s.rx.data() + s.rx_bytes, want});
      if (!n.ok()) {
        keep = false;
        break;
      }
      if (n.value() == 0) break;
      s.rx_bytes += n.value();
      budget -= n.value();
      s.last_rx_s = impl.time_s;
    }
    std::size_t at = 0;
    for (int handled = 0; keep && handled < config.rtde_packages_per_tick; ++handled) {
      auto framed = ur::frame_package({s.rx.data() + at, s.rx_bytes - at});
      if (!framed.ok()) {
        keep = framed.status().code() == ErrorCode::kUnavailable;
        break;
      }
      at += framed->total_bytes;
      keep = handle_rtde(impl, config, s, framed.value());
    }
    if (keep) {
      std::memmove(s.rx.data(), s.rx.data() + at, s.rx_bytes - at);
      s.rx_bytes -= at;
    }
    if (keep && !s.started && impl.time_s - s.last_rx_s > config.rtde_idle_timeout_s) {
      ++impl.counters.idle_closed;
      queue_message(impl, s, ur::MessageLevel::kError, "closing: no request for %.1f s and no synchronisation running",
                    config.rtde_idle_timeout_s);
      CGRASP_LOG_WARN("sim", "rtde: client %d idle for %.1f s, closed", s.id, config.rtde_idle_timeout_s);
      flush_and_close(impl, s);
    } else if (!keep) {
      close_session(impl, s);
    }
  }
}

// Queues the output packages due at this robot time and flushes every client's queue.
void publish_rtde(UrSimController::Impl& impl, const UrSimConfig& config) {
  for (RtdeSession& s : impl.sessions) {
    if (s.id == 0) continue;
    bool keep = s.fd.valid();
    if (keep && s.started && !impl.silent) {
      for (auto& r : s.outputs) {
        if (impl.time_s + 1e-9 < r.next_due_s) continue;
        r.next_due_s += r.period_s;
        if (r.next_due_s < impl.time_s) r.next_due_s = impl.time_s + r.period_s;  // fell behind: skip
        ur::DataPackageWriter w(impl.reply, r.setup);
        for (std::size_t i = 0; i < r.setup.field_count; ++i) put_field(w, impl, r.vars[i]);
        if (const auto bytes = w.finish(); bytes.ok()) {
          std::span<const std::uint8_t> package(impl.reply.data(), bytes.value());
          if (s.protocol == ur::kRtdeProtocolVersion1) {
            // Version 1 data packages carry no recipe id: header, then the fields.
            const std::size_t size = bytes.value() - 1;
            std::memmove(impl.reply.data() + 3, impl.reply.data() + 4, size - 3);
            impl.reply[0] = static_cast<std::uint8_t>(size >> 8);
            impl.reply[1] = static_cast<std::uint8_t>(size);
            package = package.first(size);
          }
          queue(s, package, &impl.counters.output_packages_dropped);
          ++impl.counters.data_packages_sent;
        }
      }
    }
    if (keep && s.tx_bytes > 0) {
      auto sent = ur::send_some(s.fd.get(), {s.tx.data(), s.tx_bytes});
      if (!sent.ok()) {
        keep = false;
      } else if (sent.value() > 0) {
        std::memmove(s.tx.data(), s.tx.data() + sent.value(), s.tx_bytes - sent.value());
        s.tx_bytes -= sent.value();
        s.last_tx_drain_s = impl.time_s;
      }
    }
    if (s.tx_bytes == 0) s.last_tx_drain_s = impl.time_s;
    if (keep && impl.time_s - s.last_tx_drain_s > config.rtde_idle_timeout_s) {
      ++impl.counters.idle_closed;
      CGRASP_LOG_WARN("sim", "rtde: client %d has not read for %.1f s, closed", s.id, config.rtde_idle_timeout_s);
      keep = false;
    }
    if (!keep) close_session(impl, s);
  }
}

}  // namespace

void UrSimController::run() noexcept {
  const auto period_ns = static_cast<std::int64_t>(impl_->dt_s * 1e9);
  if (config_.realtime_priority > 0) {
    sched_param p{};
    p.sched_priority = config_.realtime_priority;
    const bool granted = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    std::lock_guard lock(mutex_);
    impl_->counters.realtime = granted;
  }
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  CGRASP_LOG_INFO("sim", "UR controller on %s: RTDE %u, script %u, %g Hz, accepting %s", config_.bind_address.c_str(),
                  rtde_port_, script_port_, config_.control_rate_hz, config_.allowed_peer.c_str());
  while (running_.load(std::memory_order_relaxed)) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t late_ns = (now.tv_sec - next.tv_sec) * 1'000'000'000LL + (now.tv_nsec - next.tv_nsec);
    std::lock_guard lock(mutex_);
    if (late_ns > period_ns) {
      ++impl_->counters.late_ticks;
      if (late_ns > 10 * period_ns) next = now;  // a long stall: restart the schedule
    }
    accept_all(*impl_);
    receive_rtde(*impl_, config_);
    serve_scripts(*impl_, config_);
    step_robot(*impl_);
    impl_->time_s += impl_->dt_s;
    publish_rtde(*impl_, config_);
    timespec done{};
    clock_gettime(CLOCK_MONOTONIC, &done);
    impl_->execution_time_s =
        static_cast<double>(done.tv_sec - now.tv_sec) + 1e-9 * static_cast<double>(done.tv_nsec - now.tv_nsec);
  }
}

}  // namespace cgrasp::hal::sim
