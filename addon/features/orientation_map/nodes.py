"""The "Orientation Map" shader node group: an orientation-map texel (Color, Alpha) decoded into the
Normal and Tangent a Principled BSDF takes, built with the node API.

Decoding (docs/orientation_map.md): q = [w, v] with v = 2 Color - 1, w = 2 Alpha - 1, normalized
(an RGBA8 texel is a rounded unit quaternion); a unit vector e turns to
R(q) e = e + 2 w (v x e) + 2 v x (v x e), so T = R(q) X and N = R(q) Z (object space), then
Vector Transform to world space (N as a normal, T as a vector) and normalized.
"""

import bpy

from ...blender.materials import new_material

GROUP_NAME = "Orientation Map"


def _feed(socket, v, links):
    """Link an output socket into `socket`, or set its value."""
    if isinstance(v, bpy.types.NodeSocket):
        links.new(v, socket)
    else:
        socket.default_value = v


def _math(nodes, op, a=None, b=None, c=None, links=None):
    node = nodes.new("ShaderNodeMath")
    node.operation = op
    for i, v in enumerate((a, b, c)):
        if v is not None:
            _feed(node.inputs[i], v, links)
    return node.outputs["Value"]


def _vmath(nodes, op, a=None, b=None, c=None, scale=None, links=None, value=False):
    node = nodes.new("ShaderNodeVectorMath")
    node.operation = op
    for i, v in enumerate((a, b, c)):
        if v is not None:
            _feed(node.inputs[i], v, links)
    if scale is not None:
        _feed(node.inputs["Scale"], scale, links)
    return node.outputs["Value" if value else "Vector"]


def _rotate_axis(nodes, links, v, two_w, axis):
    """R(q) axis = axis + 2 w (v x axis) + 2 v x (v x axis), from unit q's vector part v and 2 w."""
    u = _vmath(nodes, "CROSS_PRODUCT", v, axis, links=links)
    a = _vmath(nodes, "SCALE", u, scale=two_w, links=links)
    u2 = _vmath(nodes, "CROSS_PRODUCT", v, u, links=links)
    b = _vmath(nodes, "SCALE", u2, scale=2.0, links=links)
    s = _vmath(nodes, "ADD", a, b, links=links)
    return _vmath(nodes, "ADD", s, axis, links=links)


def _to_world(nodes, links, vec, kind):
    node = nodes.new("ShaderNodeVectorTransform")
    node.vector_type = kind
    node.convert_from = "OBJECT"
    node.convert_to = "WORLD"
    # By name: Blender 5.3's node has a hidden LightIndex input before Vector (inputs[0] there).
    links.new(vec, node.inputs["Vector"])
    return _vmath(nodes, "NORMALIZE", node.outputs["Vector"], links=links)


def _new_group(name, outputs):
    ng = bpy.data.node_groups.new(name, "ShaderNodeTree")
    ng.interface.new_socket("Color", in_out="INPUT", socket_type="NodeSocketColor")
    alpha = ng.interface.new_socket("Alpha", in_out="INPUT", socket_type="NodeSocketFloat")
    alpha.default_value = 1.0
    for out, kind in outputs:
        ng.interface.new_socket(out, in_out="OUTPUT", socket_type=f"NodeSocket{kind}")
    return ng, ng.nodes.new("NodeGroupInput"), ng.nodes.new("NodeGroupOutput")


def _decode(nodes, links, gin):
    """(R(q) X, R(q) Z, w) of the texel on the group input (not normalized: R(q) of a unit q)."""
    v = _vmath(nodes, "MULTIPLY_ADD", gin.outputs["Color"], (2.0, 2.0, 2.0), (-1.0, -1.0, -1.0), links=links)
    w = _math(nodes, "MULTIPLY_ADD", gin.outputs["Alpha"], 2.0, -1.0, links=links)
    vv = _vmath(nodes, "DOT_PRODUCT", v, v, links=links, value=True)
    ww = _math(nodes, "MULTIPLY", w, w, links=links)
    inv = _math(nodes, "INVERSE_SQRT", _math(nodes, "ADD", vv, ww, links=links), links=links)
    vn = _vmath(nodes, "SCALE", v, scale=inv, links=links)
    two_w = _math(nodes, "MULTIPLY", _math(nodes, "MULTIPLY", w, inv, links=links), 2.0, links=links)
    return _rotate_axis(nodes, links, vn, two_w, (1.0, 0.0, 0.0)), _rotate_axis(nodes, links, vn, two_w,
                                                                                (0.0, 0.0, 1.0)), w


def build_group(name: str = GROUP_NAME):
    """A new shader node group `name`: inputs Color, Alpha (an orientation-map texel, object space);
    outputs Normal, Tangent (world space, unit), Object Normal, Object Tangent, Sign (-1 mirrored)."""
    ng, gin, gout = _new_group(name, (("Normal", "Vector"), ("Tangent", "Vector"), ("Object Normal", "Vector"),
                                      ("Object Tangent", "Vector"), ("Sign", "Float")))
    nodes, links = ng.nodes, ng.links
    tangent, normal, w = _decode(nodes, links, gin)
    links.new(_to_world(nodes, links, normal, "NORMAL"), gout.inputs["Normal"])
    links.new(_to_world(nodes, links, tangent, "VECTOR"), gout.inputs["Tangent"])
    links.new(_vmath(nodes, "NORMALIZE", normal, links=links), gout.inputs["Object Normal"])
    links.new(_vmath(nodes, "NORMALIZE", tangent, links=links), gout.inputs["Object Tangent"])
    links.new(_math(nodes, "SIGN", w, links=links), gout.inputs["Sign"])
    _arrange(ng)
    return ng


TANGENT_GROUP_NAME = "Orientation Map (Tangent Space)"


def build_tangent_group(name: str = TANGENT_GROUP_NAME, uv_map: str = ""):
    """A new shader node group for tangent-space maps: the decoded frame's N and T, given in the
    mesh's own (T, B, N), turned to world space by two Normal Map nodes (tangent space, `uv_map`,
    '' = the active one), which apply the mesh's bitangent sign: normalize(c.x T + c.y B + c.z N)."""
    ng, gin, gout = _new_group(name, (("Normal", "Vector"), ("Tangent", "Vector")))
    nodes, links = ng.nodes, ng.links
    tangent, normal, _w = _decode(nodes, links, gin)
    for vec, out in ((normal, "Normal"), (tangent, "Tangent")):
        colour = _vmath(nodes, "MULTIPLY_ADD", vec, (0.5, 0.5, 0.5), (0.5, 0.5, 0.5), links=links)
        nmap = nodes.new("ShaderNodeNormalMap")
        nmap.space = "TANGENT"
        nmap.uv_map = uv_map
        links.new(colour, nmap.inputs["Color"])
        links.new(nmap.outputs["Normal"], gout.inputs[out])
    _arrange(ng)
    return ng


def orientation_map_group():
    """The node group GROUP_NAME, built once per file (a group of that name made elsewhere, without
    our outputs, is left alone and a new one made beside it)."""
    ng = bpy.data.node_groups.get(GROUP_NAME)
    if ng is not None and ng.bl_idname == "ShaderNodeTree" and "Tangent" in ng.interface.items_tree:
        return ng
    return build_group()


def _arrange(ng):
    """Columns by link depth so the group reads left to right when opened."""
    depth = {n: 0 for n in ng.nodes}
    for _ in range(len(ng.nodes)):
        changed = False
        for link in ng.links:
            d = depth[link.from_node] + 1
            if d > depth[link.to_node]:
                depth[link.to_node] = d
                changed = True
        if not changed:
            break
    rows = {}
    for n in ng.nodes:
        k = depth[n]
        n.location = (220 * k, -160 * rows.get(k, 0))
        rows[k] = rows.get(k, 0) + 1


def principal_input(bsdf, *names):
    """The first of `names` that the Principled BSDF has (inputs were renamed in 4.0: Anisotropic
    and Specular IOR Level)."""
    for name in names:
        if name in bsdf.inputs:
            return bsdf.inputs[name]
    raise KeyError(f"Principled BSDF has none of the inputs {names}")


def texel_node(nodes, image, interpolation="Linear"):
    """An Image Texture node reading an orientation map as data (the image's colour space and alpha
    mode are set at the bake: Non-Color, channel-packed)."""
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = interpolation
    tex.extension = "EXTEND"
    return tex


def orientation_material(name, image, *, anisotropic=0.8, roughness=0.3, base_color=(0.8, 0.8, 0.8, 1.0),
                         interpolation="Linear", tangent_space_uv_map=None):
    """A material whose Principled BSDF takes Normal and Tangent from the orientation map `image`
    (anisotropic specular along T, diffuse by N). tangent_space_uv_map: the map is tangent space,
    decoded by the tangent-space group on that UV map's tangents ('' the active one)."""
    mat = new_material(name)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
    tex = texel_node(nodes, image, interpolation)
    group = nodes.new("ShaderNodeGroup")
    if tangent_space_uv_map is None:
        group.node_tree = orientation_map_group()
    else:
        group.node_tree = build_tangent_group(uv_map=tangent_space_uv_map)
    links.new(tex.outputs["Color"], group.inputs["Color"])
    links.new(tex.outputs["Alpha"], group.inputs["Alpha"])
    links.new(group.outputs["Normal"], bsdf.inputs["Normal"])
    links.new(group.outputs["Tangent"], bsdf.inputs["Tangent"])
    _set_look(bsdf, anisotropic, roughness, base_color)
    tex.location, group.location = (-700, 0), (-350, 0)
    return mat


def true_tangent_material(name, uv_map, *, anisotropic=0.8, roughness=0.3, base_color=(0.8, 0.8, 0.8, 1.0)):
    """The same look driven by the mesh itself: the Tangent node (UV map) and the shading normal."""
    mat = new_material(name)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
    tangent = nodes.new("ShaderNodeTangent")
    tangent.direction_type = "UV_MAP"
    tangent.uv_map = uv_map
    links.new(tangent.outputs["Tangent"], bsdf.inputs["Tangent"])
    _set_look(bsdf, anisotropic, roughness, base_color)
    tangent.location = (-350, -200)
    return mat


def _set_look(bsdf, anisotropic, roughness, base_color):
    bsdf.inputs["Base Color"].default_value = base_color
    bsdf.inputs["Roughness"].default_value = roughness
    principal_input(bsdf, "Anisotropic").default_value = anisotropic
    principal_input(bsdf, "Metallic").default_value = 0.0
    principal_input(bsdf, "Specular IOR Level", "Specular").default_value = 1.0
