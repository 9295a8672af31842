// libFuzzer target for the RTDE parser: frames every package in the input stream and hands each
// payload to every parser (whatever its type byte says: a hostile peer chooses both), then reads
// data packages against a fixed recipe and against a recipe parsed from the input itself. The
// parsers must reject or accept, never crash, read out of bounds or hit undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cgrasp/hal/ur/rtde_protocol.hpp"

namespace {

using namespace cgrasp::hal::ur;

RecipeSetup backend_output_recipe() {
  RecipeSetup r;
  r.recipe_id = 1;
  const DataType types[] = {DataType::kDouble, DataType::kVector6d, DataType::kVector6d, DataType::kVector6d,
                            DataType::kInt32,  DataType::kInt32,    DataType::kUint32,   DataType::kInt32};
  for (DataType t : types) r.types[r.field_count++] = t;
  return r;
}

void read_all_fields(std::span<const std::uint8_t> payload, const RecipeSetup& recipe) {
  DataPackageReader reader(payload, recipe);
  if (!reader.status().ok()) return;
  volatile double sink = 0.0;
  for (std::size_t i = 0; i < recipe.field_count; ++i) {
    for (std::size_t e = 0; e < 6; ++e) sink = sink + reader.get_as_double(i, e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const RecipeSetup fixed = backend_output_recipe();
  std::span<const std::uint8_t> stream(data, size);
  RecipeSetup learned = fixed;
  while (!stream.empty()) {
    auto framed = frame_package(stream);
    if (!framed.ok()) break;  // partial package or broken size: a real peer would be dropped
    const Package& p = framed.value();
    (void)parse_request_protocol_version(p.payload);
    (void)parse_accepted(p.payload);
    (void)parse_urcontrol_version(p.payload);
    if (auto m = parse_text_message(p.payload); m.ok()) {
      volatile std::size_t n = m->message.size() + m->source.size();
      (void)n;
    }
    if (auto m = parse_text_message_v1(p.payload); m.ok()) {
      volatile std::size_t n = m->message.size();
      (void)n;
    }
    if (auto o = parse_setup_outputs_request(p.payload); o.ok()) {
      for_each_csv_item(o->names_csv, [](std::string_view item) { (void)data_type_from_string(item); });
    }
    if (auto r = parse_setup_reply(p.payload); r.ok() && r->first_invalid() == r->field_count) learned = r.value();
    (void)data_package_recipe_id(p.payload);
    read_all_fields(p.payload, fixed);
    read_all_fields(p.payload, learned);
    stream = stream.subspan(p.total_bytes);
  }
  return 0;
}
