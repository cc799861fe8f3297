#include "app/gui/map_view_bar.h"

#include <QAction>
#include <QComboBox>
#include <QLabel>

#include <functional>

namespace envy::gui {

using nodes::ImageLayer;

MapViewBar::MapViewBar(QWidget* parent) : QToolBar("Map view", parent) {
    setObjectName("mapview");
    map_ = addAction("Map");
    map_->setCheckable(true);
    map_->setChecked(true);
    map_->setShortcut(QKeySequence(Qt::Key_M));
    map_->setToolTip("show the map view beside the render (M)");
    projection_ = new QComboBox;
    projection_->addItem("Lat-long", int(MapProjection::LatLong));
    projection_->addItem("Hemispheres", int(MapProjection::Hemispheres));
    projection_->setToolTip("the map as a lat-long image or as the paper's top and bottom hemispheres (H toggles)");
    addWidget(projection_);
    // Key-only actions live on the window (a tool bar would give each a button).
    QWidget* keys = parent ? parent : this;
    auto keyAction = [this, keys](QKeySequence key, std::function<void()> f) {
        auto* a = new QAction(this);
        a->setShortcut(key);
        a->setShortcutContext(Qt::WindowShortcut);
        connect(a, &QAction::triggered, this, std::move(f));
        keys->addAction(a);
    };
    keyAction(QKeySequence(Qt::Key_H), [this] {
        setProjection(settings().projection == MapProjection::LatLong ? MapProjection::Hemispheres : MapProjection::LatLong);
    });

    addSeparator();
    auto overlay = [this](const char* text, const char* tip, bool on) {
        QAction* a = addAction(text);
        a->setCheckable(true);
        a->setChecked(on);
        a->setToolTip(tip);
        connect(a, &QAction::toggled, this, &MapViewBar::changed);
        return a;
    };
    outline_ = overlay("Outline", "the selection mask's outline", true);
    delta_ = overlay("Δ", "Δ of the Select upstream: green where positive, red where negative (the paper's Fig. 2)", false);
    brightest_ = overlay("ω_c", "the foreground's brightest direction", true);
    translation_ = overlay("ω_r→ω_t", "translation nodes: reference and target directions and the pivot's direction", true);

    addSeparator();
    addWidget(new QLabel(" Layer "));
    layer_ = new QComboBox;
    layer_->addItem("Lf + Lb", int(ImageLayer::Sum));
    layer_->addItem("Lf (foreground)", int(ImageLayer::Foreground));
    layer_->addItem("Lb (background)", int(ImageLayer::Background));
    layer_->setToolTip("what of a Layers output the map and the render show (Shift+S, Shift+F, Shift+B; L cycles)");
    addWidget(layer_);
    const std::pair<QKeySequence, ImageLayer> layerKeys[] = {{QKeySequence(Qt::SHIFT | Qt::Key_S), ImageLayer::Sum},
                                                        {QKeySequence(Qt::SHIFT | Qt::Key_F), ImageLayer::Foreground},
                                                        {QKeySequence(Qt::SHIFT | Qt::Key_B), ImageLayer::Background}};
    for (const auto& [key, layer] : layerKeys) keyAction(key, [this, l = layer] { setLayer(l); });
    keyAction(QKeySequence(Qt::Key_L), [this] { layer_->setCurrentIndex((layer_->currentIndex() + 1) % layer_->count()); });

    connect(projection_, qOverload<int>(&QComboBox::currentIndexChanged), this, &MapViewBar::changed);
    connect(layer_, qOverload<int>(&QComboBox::currentIndexChanged), this, &MapViewBar::changed);
    connect(map_, &QAction::toggled, this, &MapViewBar::changed);
}

MapViewSettings MapViewBar::settings() const {
    MapViewSettings s;
    s.projection = MapProjection(projection_->currentData().toInt());
    s.layer = ImageLayer(layer_->currentData().toInt());
    s.overlays.outline = outline_->isChecked();
    s.overlays.delta = delta_->isChecked();
    s.overlays.brightest = brightest_->isChecked();
    s.overlays.translation = translation_->isChecked();
    return s;
}

bool MapViewBar::mapShown() const { return map_->isChecked(); }

void MapViewBar::setProjection(MapProjection p) { projection_->setCurrentIndex(projection_->findData(int(p))); }

void MapViewBar::setLayer(ImageLayer layer) { layer_->setCurrentIndex(layer_->findData(int(layer))); }

void MapViewBar::setMapShown(bool on) { map_->setChecked(on); }

}  // namespace envy::gui
