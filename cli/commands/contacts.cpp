// freehoi contacts STORE --out STORE: contact maps and part contacts of every sample.
#include "graphs/contacts.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

class Contacts : public Command {
 public:
  std::string name() const override { return "contacts"; }
  std::string help() const override {
    return "contact maps (the paper's algorithm) and the 17 part contacts with the 7-bit label "
           "for every sample with ObjectPoints and HandVertices, into a new store (other "
           "samples are copied)";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", o_.input_store, "input store"), "/input_store");
    require(c.add_option("--out", o_.out_store, "output store"), "/out_store");
    c.add_option("--alpha", o_.settings.alpha, "upper vote quantile kept as candidates");
    c.add_option("--beta", o_.settings.beta, "distance quantile");
    c.add_option("--gamma", o_.settings.gamma, "expansion radius in mean k-NN distances");
    add_run_flags(c, o_.run, kStoreFlags | kDeflateFlag,
                  "continue the output store: skip samples it already holds");
  }
  int run() override {
    const ContactsResult r = compute_contacts(o_);
    std::printf(
        "contacts: %zu samples read, %zu already in the output, %zu written, %zu with contact "
        "maps, %zu failed%s\n",
        r.read, r.skipped, r.written, r.with_contacts, r.failed,
        r.interrupted ? ", INTERRUPTED" : "");
    print_duplicates(r.duplicates);
    return r.interrupted ? kExitInterrupted : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  ContactsOptions o_;
  SettingsOf<ContactsOptions> settings_{o_, "/out_store"};
};

}  // namespace

std::unique_ptr<Command> make_contacts_command() { return std::make_unique<Contacts>(); }

}  // namespace freehoi
