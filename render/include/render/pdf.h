#pragma once
// The vector scene (render/svg.h) as a one-page PDF, for papers: pdflatex includes it directly.
// Drawn with cairo's PDF surface: lines, curves and markers as vector paths, text as text in the
// scene's font (a TrueType subset embedded, so pdftotext and a reader's search find the labels),
// images embedded losslessly. One scene pixel is one PDF point (1/72 inch). The bytes are the
// same on every run: the document's creation date is fixed, not the clock's.

#include <string>

#include "render/svg.h"

namespace render {

// The PDF document of `scene`. Throws std::runtime_error when the font cannot be used or cairo
// fails (naming cairo's status).
std::string to_pdf(const VectorScene& scene);
// Whether `path` names a PDF (its extension .pdf, any case).
bool is_pdf_path(const std::string& path);
// Writes the PDF of `scene` to `path` atomically.
void write_pdf(const VectorScene& scene, const std::string& path);

}  // namespace render
