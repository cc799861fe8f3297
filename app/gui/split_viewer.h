#pragma once
/// \file The split viewer: the render (the Viewer) and the map view side by side, both live,
/// over one evaluator. For the output the window views it asks nodes::planView() what to
/// evaluate — the render lit by Lf, Lb or Lf + Lb through an envy.Render, and the map — and
/// shows both; hovering a render pixel marks on the map the texels that light it most
/// (nodes::RenderPixelQuery) and the status line reads the pixel; hovering the map reads
/// the texel's direction and radiance.
#include <QLabel>
#include <QSplitter>

#include <memory>
#include <string>

#include "app/gui/map_preview.h"
#include "app/gui/map_view.h"
#include "nodes/pixel_query.h"
#include "nodes/view_plan.h"

namespace envy::gui {

class MapViewBar;
class Preview;
class Viewer;

class SplitViewer : public QSplitter {
    Q_OBJECT
public:
    /// Holds \p viewer (left) and a map view (right); \p bar's controls choose what the map
    /// and the render show.
    SplitViewer(Viewer& viewer, Preview& preview, MapViewBar& bar, QWidget* parent = nullptr);
    ~SplitViewer() override;

    /// Shows output \p output of \p node of \p graph at \p frame; \p strokeNode is the
    /// selected node if it takes strokes (its scene is rendered, to paint on). The render
    /// comes to the window through \p preview's updated(); the map is shown here.
    void request(const nodes::Graph& graph, const std::string& node, const std::string& output,
                 const std::string& strokeNode, int frame);
    /// Nothing to view: both panes say \p why.
    void clear(const QString& why);

    /// Stops the map's evaluation for good: call before the Preview (whose evaluator it
    /// uses) goes. The destructor does it too.
    void shutdown();

    MapViewWidget& mapView() { return *map_; }
    MapPreview& mapPreview() { return *mapPreview_; }
    const nodes::ViewPlan& plan() const { return plan_; }
    /// The status line's readout of what is under the cursor.
    QLabel* readout() { return readout_; }

    /// What hovering image point \p p of the render does (the viewer's mouse move calls it).
    void hoverRender(QPointF p);
    /// What hovering map image point \p p does.
    void hoverMap(QPointF p);

protected:
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    void requestMap();
    void onMap(const MapPreviewUpdate& u);

    Viewer& viewer_;
    Preview& preview_;
    MapViewBar& bar_;
    MapViewWidget* map_;
    std::unique_ptr<MapPreview> mapPreview_;
    QLabel* readout_;
    nodes::RenderPixelQuery pixelQuery_;
    nodes::ViewPlan plan_;
    bool mapAfterRender_ = false;  ///< the map is requested when the render's result arrives
    int frame_ = 1;
    nodes::ValuePtr shownRender_;  ///< the Image value on the viewer (linear pixels)
    QString shownRenderNode_;
    QString lastNote_;  ///< the map overlays' last note on the readout
    // What the last request asked for, to re-plan when the bar changes.
    const nodes::Graph* graph_ = nullptr;
    std::string node_, output_, strokeNode_;
};

}  // namespace envy::gui
