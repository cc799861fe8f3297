#pragma once
/// \file Registration functions of the built-in node types, one per file in this folder.
/// registerBuiltinNodeTypes (nodes/registry.cpp) calls each of them.
namespace envy::nodes {

class NodeRegistry;

void registerEnvMap(NodeRegistry& reg);              // envmap.cpp      "envy.EnvMap"
void registerScene(NodeRegistry& reg);               // scene.cpp       "envy.Scene"
void registerWrite(NodeRegistry& reg);               // write.cpp       "envy.Write"
void registerWriteImage(NodeRegistry& reg);          // write_image.cpp "envy.WriteImage"
void registerWriteLayers(NodeRegistry& reg);         // write_layers.cpp "envy.WriteLayers"
void registerReadLayers(NodeRegistry& reg);          // read_layers.cpp "envy.ReadLayers"
void registerRender(NodeRegistry& reg);              // render.cpp      "envy.Render"
void registerSelect(NodeRegistry& reg);              // select.cpp      "envy.Select"
void registerFillIn(NodeRegistry& reg);              // fill_in.cpp     "envy.FillIn"
void registerMerge(NodeRegistry& reg);               // merge.cpp       "envy.Merge"
void registerSwap(NodeRegistry& reg);                // swap.cpp        "envy.Swap"
void registerBrightness(NodeRegistry& reg);          // brightness.cpp  "envy.Brightness"
void registerContrast(NodeRegistry& reg);            // contrast.cpp    "envy.Contrast"
void registerRotate(NodeRegistry& reg);              // rotate.cpp      "envy.Rotate"
void registerTranslateHighlight(NodeRegistry& reg);  // translate.cpp   "envy.TranslateHighlight"
void registerTranslateShadow(NodeRegistry& reg);     // translate.cpp   "envy.TranslateShadow"
void registerBlur(NodeRegistry& reg);                // blur.cpp        "envy.Blur"
void registerSharpen(NodeRegistry& reg);             // sharpen.cpp     "envy.Sharpen"

}  // namespace envy::nodes
