// TouchConfig as JSON (a run's config.json), every field by its name.
#pragma once

#include <nlohmann/json.hpp>

#include "systems/touch/touch_config.hpp"

namespace freehoi {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(
    TouchConfig, object_points, hand_vertices, text_dim, hash_buckets, external_text_dim,
    external_text_tokens, text_pool_heads, point_width, cvae_latent, kl_weight, latent, layers,
    heads, feed_forward, dropout, local_object, local_hand, first_local_block, condition_drop,
    diffusion_steps, lambda_simple, lambda_global, lambda_dmap, refiner_simple, refiner_global,
    refiner_physics, refiner_pene, refiner_contact, refiner_cycle, refiner_self, refiner_anatomy)

}  // namespace freehoi
