#include "cli/command_table.hpp"

namespace freehoi {

// Each is defined in cli/commands/<name>.cpp.
std::unique_ptr<Command> make_demo_command();
std::unique_ptr<Command> make_import_meshes_command();
std::unique_ptr<Command> make_synth_clips_command();
std::unique_ptr<Command> make_synth_objects_command();
std::unique_ptr<Command> make_construct_command();
std::unique_ptr<Command> make_reconstruct_command();
std::unique_ptr<Command> make_build_dataset_command();
std::unique_ptr<Command> make_recovery_command();
std::unique_ptr<Command> make_dsc_prompts_command();
std::unique_ptr<Command> make_contacts_command();
std::unique_ptr<Command> make_split_command();
std::unique_ptr<Command> make_synth_hoi_command();
std::unique_ptr<Command> make_train_command();
std::unique_ptr<Command> make_generate_command();
std::unique_ptr<Command> make_evaluate_command();
std::unique_ptr<Command> make_info_command();
std::unique_ptr<Command> make_query_command();
std::unique_ptr<Command> make_show_command();
std::unique_ptr<Command> make_export_command();
std::unique_ptr<Command> make_render_command();
std::unique_ptr<Command> make_review_command();
std::unique_ptr<Command> make_merge_command();
std::unique_ptr<Command> make_slurm_script_command();
std::unique_ptr<Command> make_schema_command();
std::unique_ptr<Command> make_hand_command();
std::unique_ptr<Command> make_data_dir_command();
std::unique_ptr<Command> make_settings_command();
std::unique_ptr<Command> make_rerun_command();

std::vector<std::unique_ptr<Command>> make_commands() {
  std::vector<std::unique_ptr<Command>> all;
  for (auto make :
       {make_demo_command,          make_import_meshes_command, make_synth_clips_command,
        make_synth_objects_command, make_construct_command,     make_reconstruct_command,
        make_build_dataset_command, make_recovery_command,      make_dsc_prompts_command,
        make_contacts_command,      make_split_command,         make_synth_hoi_command,
        make_train_command,         make_generate_command,      make_evaluate_command,
        make_info_command,          make_query_command,         make_show_command,
        make_export_command,        make_render_command,        make_review_command,
        make_merge_command,         make_slurm_script_command,  make_schema_command,
        make_hand_command,          make_data_dir_command,      make_settings_command,
        make_rerun_command})
    all.push_back(make());
  return all;
}

std::unique_ptr<Command> make_command(const std::string& name) {
  for (auto& c : make_commands())
    if (c->name() == name) return std::move(c);
  return nullptr;
}

}  // namespace freehoi
