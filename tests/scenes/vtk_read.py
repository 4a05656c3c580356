#!/usr/bin/python3
"""Reads a wcsph .pvd collection and its .vtp files with VTK's own readers (python3-vtk9) and
prints what they hold as JSON on stdout, for tests/scenes/test_exports.cpp to compare with the
PLY files of the same frames.

The .pvd is parsed with vtkXMLDataParser, the XML parser ParaView's PVD reader is built on (VTK's
Python package has no collection reader of its own); each DataSet is read with
vtkXMLPolyDataReader. Mesh PLY files named on the command line are read with vtkPLYReader.

usage: vtk_read.py COLLECTION.pvd [MESH.ply ...]
"""
import json
import os
import sys

from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkIOXMLParser import vtkXMLDataParser
from vtkmodules.util.numpy_support import vtk_to_numpy


class Failed(Exception):
    pass


def values(vtk_array):
    return vtk_to_numpy(vtk_array).reshape(-1).tolist()


def cells(cell_array):
    offsets = vtk_to_numpy(cell_array.GetOffsetsArray()).tolist()
    connectivity = vtk_to_numpy(cell_array.GetConnectivityArray()).tolist()
    return {"count": cell_array.GetNumberOfCells(), "offsets": offsets,
            "connectivity": connectivity}


def polydata(poly):
    point_data = poly.GetPointData()
    arrays = {}
    for k in range(point_data.GetNumberOfArrays()):
        a = point_data.GetArray(k)
        arrays[a.GetName()] = {"components": a.GetNumberOfComponents(), "values": values(a)}
    field = poly.GetFieldData()
    fields = {field.GetArray(k).GetName(): values(field.GetArray(k))
              for k in range(field.GetNumberOfArrays())}
    return {"points": values(poly.GetPoints().GetData()) if poly.GetPoints() else [],
            "verts": cells(poly.GetVerts()), "polys": cells(poly.GetPolys()),
            "arrays": arrays, "field": fields}


def run(reader, path):
    """Runs a VTK reader on path; any error or warning it reports fails the read."""
    reports = []
    for event in ("ErrorEvent", "WarningEvent"):
        reader.AddObserver(event, lambda obj, ev, calldata=None: reports.append(ev))
    reader.SetFileName(path)
    reader.Update()
    if reports or reader.GetErrorCode() != 0:
        raise Failed(path + ": " + reader.GetClassName() + " reported " + ", ".join(reports))
    return polydata(reader.GetOutput())


def read_vtp(path):
    return run(vtkXMLPolyDataReader(), path)


def read_pvd(path):
    parser = vtkXMLDataParser()
    parser.SetFileName(path)
    if not parser.Parse():
        raise Failed(path + ": not XML")
    root = parser.GetRootElement()
    if root.GetName() != "VTKFile" or root.GetAttribute("type") != "Collection":
        raise Failed(path + ": not a VTKFile of type Collection")
    collection = root.FindNestedElementWithName("Collection")
    if collection is None:
        raise Failed(path + ": no Collection element")
    folder = os.path.dirname(path)
    datasets = []
    for k in range(collection.GetNumberOfNestedElements()):
        e = collection.GetNestedElement(k)
        if e.GetName() != "DataSet":
            continue
        datasets.append({"time": float(e.GetAttribute("timestep")),
                         "file": e.GetAttribute("file"),
                         "data": read_vtp(os.path.join(folder, e.GetAttribute("file")))})
    return datasets


def read_ply(path):
    return run(vtkPLYReader(), path)


def main():
    try:
        result = {"collection": read_pvd(sys.argv[1]),
                  "ply": {p: read_ply(p) for p in sys.argv[2:]}}
    except Failed as e:
        print(e, file=sys.stderr)
        return 1
    json.dump(result, sys.stdout, allow_nan=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
