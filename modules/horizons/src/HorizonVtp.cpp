// The .vtp writer, apart from the text formats so that only its users link VTK.
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <vector>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/HorizonIO.h"

namespace penumbra {

void writeHorizonVtp(const std::filesystem::path& path, const Horizon& horizon,
                     const Survey& survey) {
    checkGridMatchesSurvey(horizon.grid, survey, path.string());
    const HorizonGrid& g = horizon.grid;
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkIntArray> ilArray, xlArray;
    ilArray->SetName("IL");
    xlArray->SetName("XL");
    vtkNew<vtkFloatArray> zArray;
    zArray->SetName("Z");
    vtkNew<vtkUnsignedCharArray> cellArray;
    cellArray->SetName("cell");
    std::vector<vtkIdType> id(static_cast<std::size_t>(g.size()), -1);
    for (int64_t il = 0; il < g.inlines; ++il)
        for (int64_t xl = 0; xl < g.crosslines; ++xl) {
            if (!g.defined(il, xl)) continue;
            const InlineCrossline lines = survey.linesAt(double(il), double(xl));
            const XY xy = survey.transform.toXY(lines);
            id[g.index(il, xl)] = points->InsertNextPoint(xy.x, xy.y, -double(g.at(il, xl)));
            ilArray->InsertNextValue(int(std::lround(lines.il)));
            xlArray->InsertNextValue(int(std::lround(lines.xl)));
            zArray->InsertNextValue(g.at(il, xl));
            cellArray->InsertNextValue(static_cast<unsigned char>(g.cells[g.index(il, xl)]));
        }
    vtkNew<vtkCellArray> triangles;
    for (int64_t il = 0; il + 1 < g.inlines; ++il)
        for (int64_t xl = 0; xl + 1 < g.crosslines; ++xl) {
            const vtkIdType a = id[g.index(il, xl)], b = id[g.index(il, xl + 1)];
            const vtkIdType c = id[g.index(il + 1, xl + 1)], d = id[g.index(il + 1, xl)];
            const int defined = (a >= 0) + (b >= 0) + (c >= 0) + (d >= 0);
            if (defined == 4) {
                const vtkIdType t1[3] = {a, b, c}, t2[3] = {a, c, d};
                triangles->InsertNextCell(3, t1);
                triangles->InsertNextCell(3, t2);
            } else if (defined == 3) {
                vtkIdType t[3];
                int n = 0;
                for (vtkIdType v : {a, b, c, d})
                    if (v >= 0) t[n++] = v;
                triangles->InsertNextCell(3, t);
            }
        }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(points);
    surface->SetPolys(triangles);
    surface->GetPointData()->AddArray(ilArray);
    surface->GetPointData()->AddArray(xlArray);
    surface->GetPointData()->AddArray(zArray);
    surface->GetPointData()->AddArray(cellArray);
    surface->GetPointData()->SetActiveScalars("Z");

    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(surface);
    writer->SetDataModeToBinary();
    writer->WriteToOutputStringOn();
    if (writer->Write() != 1)
        throw Error(path.string(), "VTK could not encode the horizon surface");
    writeFileAtomically(path, writer->GetOutputString());
}

}  // namespace penumbra
