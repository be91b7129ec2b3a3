"""The neutral diagram graph: nodes, edges and clusters, with meaning but no drawing syntax.

The views (`structure`, `fsm`, `dfd`) build these objects from the checked intermediate
form; the renderers (`dot`, `mermaid`) turn them into text. Keeping the two apart means
the views never escape a label and the renderers never look at a spec. Node and cluster
kinds say what a thing *is* in the formalism (a buffer, a behaviour, a block); each
renderer has its own table of how that kind is drawn.

Everything is kept in insertion order, so the same System always gives the same text.
"""

from __future__ import annotations

from dataclasses import dataclass, field

NODE_KINDS = (
    "subsystem",  # a subsystem's core, in the structure view
    "agent",  # a whole agent, in the system view
    "device",  # a real effector or real receptor
    "buffer",  # an input or output buffer with its fields
    "memory",  # internal memory: a whole memory, or one field of it
    "behaviour",  # a state of an FSM
    "selection",  # the FSM's selection by initial conditions
    "start",  # where an FSM begins
    "block",  # a transition-function block
    "field",  # one field of an input or output buffer (DFD)
    "value",  # a built-in (steps, t) or a constant
    "note",  # a remark, e.g. "no behaviour built"
)
EDGE_KINDS = (
    "data",  # data flowing (buffers, DFD)
    "link",  # data flowing between agents (an inter-agent buffer)
    "select",  # selection -> behaviour, labelled with the initial condition
    "end",  # behaviour -> selection, taken when the terminal condition holds
    "start",  # start -> selection
    "memory",  # a subsystem's core <-> its memory (read and written)
)


@dataclass(frozen=True)
class Node:
    """A drawn thing. `label` may hold newlines; renderers escape it."""

    id: str
    label: str
    kind: str
    extension: bool = False


@dataclass(frozen=True)
class Edge:
    source: str
    target: str
    label: str = ""
    kind: str = "data"


@dataclass(frozen=True)
class Cluster:
    """A named group of nodes (and nested clusters), e.g. an agent or a buffer."""

    id: str
    label: str
    kind: str
    nodes: tuple[str, ...] = ()
    clusters: tuple[Cluster, ...] = ()


@dataclass(frozen=True)
class Graph:
    """One diagram. Nodes not named by any cluster are drawn at the top level."""

    name: str
    title: str
    direction: str  # "LR" or "TB"
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    clusters: tuple[Cluster, ...] = ()

    def node(self, node_id: str) -> Node:
        for n in self.nodes:
            if n.id == node_id:
                return n
        raise KeyError(node_id)

    def clustered(self) -> set[str]:
        """Ids of the nodes that some cluster holds."""
        out: set[str] = set()
        stack = list(self.clusters)
        while stack:
            c = stack.pop()
            out |= set(c.nodes)
            stack += c.clusters
        return out

    def all_clusters(self) -> list[Cluster]:
        out: list[Cluster] = []
        stack = list(reversed(self.clusters))
        while stack:
            c = stack.pop()
            out.append(c)
            stack += reversed(c.clusters)
        return out


@dataclass
class _OpenCluster:
    id: str
    label: str
    kind: str
    nodes: list[str] = field(default_factory=list)
    clusters: list[_OpenCluster] = field(default_factory=list)

    def freeze(self) -> Cluster:
        return Cluster(self.id, self.label, self.kind, tuple(self.nodes),
                       tuple(c.freeze() for c in self.clusters))


class GraphBuilder:
    """Collects nodes, edges and clusters; refuses duplicate ids and dangling edges.

    A node added twice with the same id is kept once (views add a memory field once per
    reader); an edge whose end does not exist is a bug in a view, so it raises.
    """

    def __init__(self, name: str, title: str, direction: str = "LR") -> None:
        self.name, self.title, self.direction = name, title, direction
        self._nodes: dict[str, Node] = {}
        self._edges: list[Edge] = []
        self._roots: list[_OpenCluster] = []
        self._clusters: dict[str, _OpenCluster] = {}

    def cluster(self, cluster_id: str, label: str, kind: str, parent: str | None = None) -> str:
        """Open (or return) a cluster; nested in `parent` when given."""
        if cluster_id in self._clusters:
            return cluster_id
        if cluster_id in self._nodes:
            raise ValueError(f"cluster id {cluster_id!r} is a node id")
        c = _OpenCluster(cluster_id, label, kind)
        self._clusters[cluster_id] = c
        (self._clusters[parent].clusters if parent else self._roots).append(c)
        return cluster_id

    def node(self, node_id: str, label: str, kind: str, *, cluster: str | None = None,
             extension: bool = False) -> str:
        if kind not in NODE_KINDS:
            raise ValueError(f"unknown node kind {kind!r}")
        if node_id in self._clusters:
            raise ValueError(f"node id {node_id!r} is a cluster id")
        if node_id not in self._nodes:
            self._nodes[node_id] = Node(node_id, label, kind, extension)
            if cluster is not None:
                self._clusters[cluster].nodes.append(node_id)
        return node_id

    def has(self, node_id: str) -> bool:
        return node_id in self._nodes

    def edge(self, source: str, target: str, label: str = "", kind: str = "data") -> None:
        if kind not in EDGE_KINDS:
            raise ValueError(f"unknown edge kind {kind!r}")
        for end in (source, target):
            if end not in self._nodes:
                raise ValueError(f"edge end {end!r} is not a node of {self.name}")
        e = Edge(source, target, label, kind)
        if e not in self._edges:
            self._edges.append(e)

    def build(self) -> Graph:
        return Graph(self.name, self.title, self.direction, tuple(self._nodes.values()),
                     tuple(self._edges), tuple(c.freeze() for c in self._roots))
