// The suite module as a Qt plugin: a host finds it with QPluginLoader by its interface id
// (PenumbraSuiteModule_iid) and installs it into its own window (SuiteModule.h).
#include "penumbra/ui/PenumbraModule.h"

namespace penumbra::ui {

class PenumbraPlugin : public PenumbraModule {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID PenumbraSuiteModule_iid FILE "penumbra-suite.json")
    Q_INTERFACES(penumbra::ui::SuiteModule)
};

}  // namespace penumbra::ui

#include "PenumbraPlugin.moc"
