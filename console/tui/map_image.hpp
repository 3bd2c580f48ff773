#pragma once
//! A campaign's success-region map as an image (Fig. 5 and Fig. 7): the cells from the trial
//! database, the geometry from the grasp plan of the shipped hand. The one builder behind
//! `graspctl export map|panel` and the console map pane's PNG key, so that both draw the same
//! picture of the same campaign, object, form and approach.

#include <filesystem>
#include <string>

#include "render/success_map.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {

//! "object/form/approach", as messages name a setting, its swept values if it has any and its
//! engine if it is not ODE: "glue_stick/2/top (controller.closing_speed=0.05) on mujoco".
std::string setting_name(const GraspSetting& setting);
//! " on ENGINE" for a setting not on ODE (nor a real hand's, which has none); empty otherwise.
std::string engine_suffix(const GraspSetting& setting);

//! One map of a campaign, titled "object, N fingers, approach" (and the swept values and the
//! engine). Throws
//! ConfigError when the setting has no finished trial yet, when the campaign places objects at
//! random (a map needs a grid), or when the database names an unknown approach or object.
render::SuccessMap build_success_map(const TrialStore& store, const CampaignInfo& campaign,
                                     const GraspSetting& setting);

//! The picture `graspctl export map` writes: the map of one setting titled with the campaign's
//! name, rendered at width x height pixels and written as PNG to path (a temporary file renamed
//! over it). Returns the areas each strategy covers. Throws ConfigError as build_success_map
//! does and RenderError when the file cannot be written.
render::CoveredAreas write_campaign_map(const TrialStore& store, const CampaignInfo& campaign,
                                        const GraspSetting& setting,
                                        const std::filesystem::path& path, int width, int height);

//! The default size of an exported map [pixels].
inline constexpr int kMapImageSize = 1024;

}  // namespace graspctl
