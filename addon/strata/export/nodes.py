"""Walking shader node trees as Cycles evaluates them: the active output for the
Cycles target, links followed through reroutes, muted links, muted nodes (their
internal pass-through links) and node groups (in through the group's active Group
Output, back out through Group Input to the group node's own input).

Shared by the material and world exporters; knows nothing of Strata's core."""

# Guards against a cyclic tree (Blender forbids them, but a file may be damaged).
_MAX_STEPS = 10000


class Source:
    """What drives an input socket.

    `output` is the node output socket feeding it (None: nothing is linked, the value
    is `constant_socket.default_value`). `stack` holds the group nodes, outermost
    first, inside whose trees `output` (or `constant_socket`) lives."""

    __slots__ = ("output", "stack", "constant_socket")

    def __init__(self, output, stack, constant_socket):
        self.output = output
        self.stack = stack
        self.constant_socket = constant_socket

    @property
    def node(self):
        return self.output.node if self.output is not None else None


def active_output(tree, idname):
    """The output node Cycles would use: `get_output_node('CYCLES')` picks the active
    output among those with target ALL or CYCLES; fall back to any such node."""
    node = tree.get_output_node('CYCLES')
    if node is not None:
        return node
    for n in tree.nodes:
        if n.bl_idname == idname and getattr(n, "target", 'ALL') in {'ALL', 'CYCLES'}:
            return n
    return None


def _group_output(tree):
    outputs = [n for n in tree.nodes if n.bl_idname == 'NodeGroupOutput']
    for n in outputs:
        if n.is_active_output:
            return n
    return outputs[0] if outputs else None


def _index(sockets, socket):
    for i, s in enumerate(sockets):
        if s == socket:
            return i
    return -1


def _live_link(socket):
    if not socket.is_linked:
        return None
    for link in socket.links:
        if link.is_valid and not link.is_muted:
            return link
    return None


def trace(socket, stack=()):
    """Follows the link into input `socket` back to the node output that drives it."""
    stack = tuple(stack)
    for _ in range(_MAX_STEPS):
        link = _live_link(socket)
        if link is None:
            return Source(None, stack, socket)
        node, out = link.from_node, link.from_socket
        if node.bl_idname == 'NodeReroute':
            socket = node.inputs[0]
            continue
        if node.mute:
            through = None
            for internal in node.internal_links:
                if internal.to_socket == out:
                    through = internal.from_socket
                    break
            if through is None:
                # A muted node without a pass-through outputs nothing.
                return Source(None, stack, socket)
            socket = through
            continue
        if node.bl_idname == 'ShaderNodeGroup':
            inner = _group_output(node.node_tree) if node.node_tree else None
            i = _index(node.outputs, out)
            if inner is None or i < 0 or i >= len(inner.inputs):
                return Source(None, stack, socket)
            socket = inner.inputs[i]
            stack = stack + (node,)
            continue
        if node.bl_idname == 'NodeGroupInput':
            if not stack:
                return Source(None, stack, socket)
            group = stack[-1]
            i = _index(node.outputs, out)
            if i < 0 or i >= len(group.inputs):
                return Source(None, stack, socket)
            socket = group.inputs[i]
            stack = stack[:-1]
            continue
        return Source(out, stack, socket)
    raise RuntimeError(f"node tree around '{socket.node.name}' is cyclic")


def node_path(source_or_node, stack=()):
    """A node's name for messages, with the groups it sits in: 'Group > Diffuse BSDF'."""
    if isinstance(source_or_node, Source):
        node, stack = source_or_node.node, source_or_node.stack
    else:
        node = source_or_node
    return " > ".join([g.name for g in stack] + [node.name])
