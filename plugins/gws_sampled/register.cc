// The only file of gws.sampled that talks to the registry.
#include <nlohmann/json.hpp>

#include "dexwrench/registry.h"
#include "gws_sampled.h"

namespace dexwrench::plugins {

void register_gws_sampled(Registry& registry) {
  registry.add<GwsMethod>(
      {"gws.sampled",
       "ours: K directions on S^5 mapped to the boundary by the contact model's support mapping",
       {json_key("contact", "contact model block, e.g. {\"type\": \"contact.pcf\", \"delta_deg\": 15} "
                            "(default: contact.pcf with its defaults)"),
        int_key("samples", 1000000, 1, 100000000, "number of directions K"),
        int_key("seed", 0, 0, 1LL << 53, "seed of the directions"),
        bool_key("normalize", true, "contact position normalization (off for Ablation 2)"),
        string_key("backend", "cpu", {"cpu", "cuda"}, "where the support mapping runs")},
       [&registry](const Config& config) {
         nlohmann::json contact = config.json("contact");
         if (contact.is_null()) contact = {{"type", "contact.pcf"}};
         auto model = registry.create<ContactModel>(contact, config.where("contact"));
         return std::make_unique<SampledGws>(std::move(model), config.integer("samples"),
                                             static_cast<std::uint64_t>(config.integer("seed")),
                                             config.boolean("normalize"),
                                             config.string("backend") == "cuda");
       }});
}

}  // namespace dexwrench::plugins
