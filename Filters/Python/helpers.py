"""One-call helpers of the multimaterial package (pure Python over the wrapped filters)."""


def _watch(algorithm):
    """The error messages of `algorithm` and its executive, collected in a list."""
    from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand
    from vtkmodules.util.misc import calldata_type

    errors = []

    @calldata_type(VTK_STRING)
    def on_error(obj, event, message):
        errors.append(message)

    algorithm.AddObserver(vtkCommand.ErrorEvent, on_error)
    algorithm.GetExecutive().AddObserver(vtkCommand.ErrorEvent, on_error)
    return errors


def _reason(errors):
    """': the first message' (VTK's 'ERROR: In file, line N\nclass (ptr): ' prefix removed)."""
    if not errors:
        return ""
    text = errors[0] or ""
    text = text.split("): ", 1)[-1].strip().splitlines()[0] if text else ""
    return ": " + text if text else ""


def read_labels(path, label_table="", auto_detect_table=True):
    """Read a label volume and its label table.

    path               .nii, .nii.gz, .mha, .mhd, .vti or .nrrd (read with mmmesh's checks:
                       NIfTI header, extent bounds)
    label_table        label table file(s) ("a.txt;a.lut"), default "": see auto_detect_table
    auto_detect_table  with label_table empty, use X.nii.txt / X.txt and X.nii.lut / X.lut
                       beside the volume (default True)

    Returns (image, table): a vtkImageData, and a dict {label: (name, (r, g, b))} with name ""
    where the table has none and a categorical colour where it has no colour ({} without a
    table). Raises ValueError (with the reader's reason) when the file cannot be read.
    """
    from .MultiMaterialFilters import vtkMultiMaterialLabelReader

    reader = vtkMultiMaterialLabelReader()
    reader.SetFileName(str(path))
    reader.SetLabelTableFileName(label_table)
    reader.SetAutoDetectLabelTable(bool(auto_detect_table))
    errors = _watch(reader)
    reader.Update()
    image = reader.GetOutput()
    if image.GetNumberOfPoints() == 0:
        raise ValueError("cannot read label volume '%s'%s" % (path, _reason(errors)))
    table = {}
    fd = image.GetFieldData()
    values = fd.GetArray("LabelTableValues")
    names = fd.GetAbstractArray("LabelTableNames")
    colors = fd.GetArray("LabelTableColors")
    if values is not None:
        for i in range(values.GetNumberOfTuples()):
            table[int(values.GetValue(i))] = (names.GetValue(i),
                                              tuple(int(c) for c in colors.GetTuple3(i)))
    return image, table


def mesh(volume, smooth=True, cure=True, min_region=64, iterations=8, background=0,
         label_table="", labels=None, **stage_parameters):
    """Mesh a label volume: the whole pipeline (cures, partition, flow), as mmmesh runs it.

    volume         a vtkImageData, or a file name (read with read_labels, table included)
    smooth         run the constrained geometric flow (default True)
    cure           run the tiny-region and non-manifold cures (default True)
    min_region     tiny-region threshold in voxels (default 64; 1 disables)
    iterations     flow iterations (default 8)
    background     background label (default 0)
    label_table    label table file(s) for names and colours (default "": the file's own)
    labels         name of the label array (default None: the active scalars)
    stage_parameters
                   any setter of the stages by name, e.g. TimeStep=0.5 (flow),
                   KeepLargestRegion=False (cure), IncludeBackground=True (partition)

    Returns the vtkMultiBlockDataSet of per-material meshes (one closed mesh per material,
    block names from the label table). Raises ValueError on invalid input or an unknown
    stage parameter.
    """
    from .MultiMaterialFilters import vtkMultiMaterialMesh
    from vtkmodules.vtkCommonDataModel import vtkDataObject

    if isinstance(volume, (str, bytes)) or hasattr(volume, "__fspath__"):
        volume, _ = read_labels(volume, label_table)
    m = vtkMultiMaterialMesh()
    m.SetInputData(volume)
    m.SetSmooth(bool(smooth))
    m.SetCure(bool(cure))
    m.SetMinimumRegionSize(int(min_region))
    m.SetNumberOfIterations(int(iterations))
    m.SetBackgroundLabel(int(background))
    if label_table:
        m.SetLabelTableFileName(label_table)
    if labels is not None:
        m.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, labels)
    stages = [m.GetCureFilter(), m.GetPartitionFilter(), m.GetFlowFilter()]
    for key, value in stage_parameters.items():
        setters = [s for s in stages if hasattr(s, "Set" + key)]
        if not setters:
            raise ValueError("no stage has a parameter %s" % key)
        for s in setters:
            getattr(s, "Set" + key)(value)
    errors = _watch(m)
    m.Update()
    if errors:
        raise ValueError("meshing failed%s" % _reason(errors))
    out = m.GetOutput()
    result = type(out)()
    result.ShallowCopy(out)
    return result


def color_by_material(source, view=None):
    """pvpython / the ParaView Python shell: colour the output of `source` (Multi-Material
    Mesh, the partition or the flow) one colour per material, the label table's colours and
    names (block field data Color and LabelName; the label number and a categorical colour
    where there is none), names in the legend.

    Shows `source` in `view` (default: the active view) coloured by BoundaryLabels component 0
    (each triangle's material) through a categorical colour map with one annotation per
    material. Returns the colour map (a ParaView lookup-table proxy).
    """
    from paraview import servermanager
    from paraview.simple import ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, Show

    view = view or GetActiveViewOrCreate('RenderView')
    data = servermanager.Fetch(source)
    annotations, colors = [], []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        block = it.GetCurrentDataObject()
        fd = block.GetFieldData()
        label = fd.GetArray('Label')
        if label is not None:
            value = label.GetVariantValue(0).ToString()
            name = fd.GetAbstractArray('LabelName')
            color = fd.GetArray('Color')
            annotations += [value, name.GetValue(0) if name is not None else value]
            if color is not None:
                colors += [c / 255.0 for c in color.GetTuple3(0)]
            else:
                from .MultiMaterialFilters import vtkMultiMaterialMesh  # noqa: F401
                golden = (int(value) * 0.6180339887498949) % 1.0
                import colorsys
                colors += list(colorsys.hsv_to_rgb(golden, 0.65, 0.85))
        it.GoToNextItem()
    # The colour map complete before the display uses it: categories whose annotations are not
    # marked initialized make the GUI guess them (a modal dialog beyond 32 values).
    lut = GetColorTransferFunction('BoundaryLabels')
    lut.AutomaticRescaleRangeMode = 'Never'  # a rescale of categories recomputes annotations
    lut.VectorMode = 'Component'
    lut.VectorComponent = 0
    lut.Annotations = annotations
    lut.IndexedColors = colors
    lut.AnnotationsInitialized = 1  # ours: the GUI must not try to guess them
    lut.InterpretValuesAsCategories = 1
    display = Show(source, view)
    ColorBy(display, ('CELLS', 'BoundaryLabels', 'X'))
    display.SetScalarBarVisibility(view, True)
    return lut
