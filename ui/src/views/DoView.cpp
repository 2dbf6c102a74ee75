#include "penumbra/ui/DoView.h"

#include <QVBoxLayout>

#include "views/View3D.h"
#include "workspace/RenderService.h"

namespace penumbra::ui {

struct DoView::Impl {
    std::unique_ptr<RenderService> service;
    View3D* view = nullptr;
    SurveySession* session = nullptr;
};

DoView::DoView(render::Backend backend, QWidget* parent) : QWidget(parent), d_(new Impl) {
    std::string chosen;
    d_->service = std::make_unique<RenderService>(render::createRenderer(backend, &chosen), chosen);
    d_->view = new View3D(d_->service.get(), this);
    d_->view->setObjectName(QStringLiteral("doView3D"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(d_->view);
    connect(d_->view, &View3D::frameShown, this,
            [this](render::Quality quality, double milliseconds, const QString&) {
                emit frameShown(quality == render::Quality::Final, milliseconds);
            });
    connect(d_->view, &View3D::renderFailed, this, &DoView::renderFailed);
}

DoView::~DoView() {
    // The view lets go of the session and the service stops before either goes.
    d_->view->setSession(nullptr);
    d_->service->cancelAndWait();
}

void DoView::setSession(SurveySession* session) {
    d_->service->cancelAndWait();
    d_->session = session;
    d_->view->setSession(session);
}

SurveySession* DoView::session() const {
    return d_->session;
}

QString DoView::backendDescription() const {
    return QString::fromStdString(d_->service->backendDescription());
}

QImage DoView::lastFrame() const {
    return d_->view->frame();
}

bool DoView::lastFrameFinal() const {
    return d_->view->framesShown() > 0 && d_->view->frameQuality() == render::Quality::Final;
}

void DoView::refresh() {
    d_->view->requestRender();
}

}  // namespace penumbra::ui
