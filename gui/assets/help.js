// Help texts of the VFleet page, one per window and per transfer-function kind.
// Written for this project (the page is a client of the Tcl session: every action is
// the Tcl command named in its help, and a script can do the same).
window.VFLEET_HELP = {
  index: {
    title: 'Contents',
    html: `<p>VFleet renders volume data by ray casting. This page is one more client of the
VFleet session: every menu item, button and drag runs a Tcl command, shown in the message
area, on the same interpreter that runs scripts and the terminal's prompt. Every page open
on the session sees the same state. Topics:</p>`,
  },
  about: {
    title: 'About VFleet',
    html: `<p><b>VFleet</b> is a Rust re-creation of the PSC VFleet volume renderer of the 1990s:
an octree-accelerated ray caster, optionally split over many renderers, driven by Tcl
scripts. This page replaces the original's X11/Motif windows; it is built into the
<code>vfleet</code> binary and served by <code>vfleet --gui</code>.</p>
<p>Anything done here can be done by a script: <b>File → Save Session as Script</b> writes a Tcl
script that replays the session to the same picture with <code>vfleet script.tcl</code>.</p>`,
  },
  main: {
    title: 'The Main Window',
    html: `<h3>Data Volumes</h3><p>The loaded data volumes in load order (the index is what
<code>free_data</code>, <code>replace_data</code> and a Table's volume selector use). Click one
to select it for <b>Free</b>.</p>
<h3>The image</h3><p>The last rendered image, on a checkerboard where it is transparent.
<b>Go!</b> (<code>render</code>) renders the current state; <b>Abort Render</b> stops a render
in progress (and a script at its next VFleet command). The image size is set in the
<b>Image</b> menu (<code>resize_image W H</code>).</p>
<p>Middle-drag (or Shift + left-drag) in the image re-centres the view:
<code>camera shift DX DY at</code> moves the look-at point only, <code>… both</code> moves the eye
with it. DX and DY are fractions of the image's larger side, y upward.</p>
<h3>Trackball</h3><p>Left-drag the sphere to turn the volume; see <a data-topic="trackball">Trackball</a>.</p>
<h3>Messages</h3><p>Every command run on the session, by any client, with its source:
<code>[gui]</code> this page or another, <code>[console]</code> a Tcl console, <code>[repl]</code> the
terminal, <code>[script]</code> a script. Results follow in grey, errors in red, and the
renderers' log lines in dim grey (hide them with <i>log lines</i>).</p>
<h3>Session</h3><p>Local or distributed mode, the image size, the last render's time (from
the start of <code>render</code> to the finished image) and the command running now.</p>`,
  },
  keys: {
    title: 'Mouse and Keys',
    html: `<table>
<tr><td>Left-drag on the trackball</td><td>turn the volume (applied on release)</td></tr>
<tr><td>Middle-drag / Shift + left-drag on the image</td><td>re-centre the view</td></tr>
<tr><td>Ctrl + Enter</td><td>Go! (render)</td></tr>
<tr><td>Esc</td><td>Abort Render (while one runs), or close a menu</td></tr>
<tr><td>Click / drag on a table graph</td><td>draw the selected component</td></tr>
<tr><td>Console: Enter / Shift + Enter / ↑ ↓</td><td>run / new line / history</td></tr>
<tr><td>Drag a window's title bar</td><td>move it</td></tr>
</table>`,
  },
  trackball: {
    title: 'Trackball',
    html: `<p>Press the left button on the sphere and drag. The start and end points are lifted
onto a sphere of radius 0.8 (points outside it onto its rim), and the rotation that takes
the first onto the second (axis = start × end) is applied to the volume <i>after</i> its
current rotation, about a fixed world axis, exactly like the Tcl command
<code>rotate ANGLE AX AY AZ</code> that the page sends on release. Screen x is world x, screen
y world y, whatever the camera looks at (as in the original), and the turn is always
about the volume's centre.</p>
<p>While you drag, small previews (128 pixels on the long side) follow the mouse; they do
not change the session. With <b>Render on release</b> on, <code>render</code> follows the
<code>rotate</code>. The sphere's lines are the volume's own: x red, y green, z blue.</p>
<p>In a script: <code>rotate</code> (relative), <code>orient</code> (absolute),
<code>set_orientation</code> with the nine numbers of the matrix, <code>get_orientation</code>.</p>`,
  },
  file: {
    title: 'File Browser',
    html: `<p>Files are chosen inside the folder that <code>vfleet --gui --root DIR</code> was given
(the working directory by default); the page cannot reach anything outside it. Double-click
a folder to enter it, ↑ to go up; double-click a file (or pick it and press the button) to
use it. For saving, type a new name.</p>
<p><b>Open Data File</b> runs <code>load_data ?options? FILE</code>. <b>Format</b>: <i>auto</i> tells
HDF4 and HDF5 apart by the file's content; an HDF5 file with several datasets takes
<code>file.h5:/dataset</code> as its name; <i>raw</i> reads a headerless array and needs its
layout: dims (x slowest, z fastest), number type, byte order and bytes to skip
(<code>-format raw -dims NX NY NZ -type u8|u16|f32 -order … -header …</code>).
<b>Physical dimensions</b> (<code>-size X Y Z</code>) give the volume's lengths, so the box is
[−X/2, X/2] × [−Y/2, Y/2] × [−Z/2, Z/2]: only the aspect ratio matters to the picture. Only the
first volume sets the box; later volumes must match it. Empty fields: a unit cube.</p>
<p>For <b>Save Image</b> the format chooser sets the file's extension, and the extension
chooses the format (<code>save_image FILE</code>): TIFF, PNG, PPM, PostScript or JPEG.</p>
<p>The commands: <code>load_data</code>, <code>load_remote_data</code>, <code>load_tfun</code>,
<code>save_tfun</code>, <code>save_image</code>, <code>source</code> (Load Tcl Script),
<code>save_session</code>, <code>camera save_list</code>/<code>load_list</code>,
<code>tfun save</code>/<code>add_file</code>.</p>`,
  },
  free: {
    title: 'Free DataVolume',
    html: `<p>Removes a data volume from the session (<code>free_data INDEX</code>); the volumes
after it move up by one. The next render rebuilds the sample volume.</p>`,
  },
  size: {
    title: 'Image Size',
    html: `<p>The size of later renders, in pixels (<code>resize_image W H</code>, 1 to 16384 each).
The fovea applies to the smaller side. The image shown keeps its size until the next Go!.</p>`,
  },
  camera: {
    title: 'Camera Controls',
    html: `<p>The camera looks from <b>From</b> (the eye) at <b>At</b>; <b>Up</b> gives the screen's
up direction (any vector not along the view). <b>Fovea</b> is the field of view in whole
degrees (1–90), on the image's smaller side. <b>Hither</b> and <b>Yon</b> are the distances
along each ray where it starts and ends. <b>Parallel</b> projection makes all rays parallel;
the view's width is then set by the fovea and the from–at distance.</p>
<p>Edits take effect when you press <b>Set</b>, which sends <code>camera set_from</code>,
<code>set_at</code>, <code>set_up</code>, <code>set_fovea</code>, <code>set_hither_yon</code> and
<code>parallel</code>/<code>perspective</code> for what you changed. As in the original,
the session keeps 3 decimals and an integer fovea. <b>Revert</b> shows the session's camera
again.</p>
<p><b>Dolly</b> moves the eye along the view by the amount (In) or back (Out); when the
amount reaches the target, the target moves too (<code>camera dolly A</code>).
<b>Twist</b> turns the up vector about the view (<code>camera twist DEG</code>).</p>
<p>The <b>camera list</b>: <b>Add current</b> (<code>camera add_cam_to_list</code>), pick one
and <b>Choose</b> (<code>camera choose I</code>; ◀ ▶ step through), <b>Clear</b>,
<b>Save…</b> (a Tcl script of <code>camera</code> commands, <code>camera save_list</code>) and
<b>Load…</b> (<code>camera load_list</code>).</p>
<p>Middle-drag in the image shifts the view (see The Main Window).</p>`,
  },
  renderer: {
    title: 'Renderer Settings',
    html: `<p>Each toggle runs <code>set_control KEY 1|0</code> at once; the next render uses it.</p>
<ul>
<li><b>Lighting</b> (<code>use_light</code>): shade by the data's gradient under a fixed light
travelling along (0, −1, −1).</li>
<li><b>Fast lighting</b> (<code>fast_light</code>): a cheaper, approximate lighting.</li>
<li><b>Specular</b> (<code>specular</code>): adds highlights.</li>
<li><b>Trilinear interpolation</b> (<code>trilin</code>): samples between voxels; slower,
smoother.</li>
<li><b>3D mipmapping</b> (<code>mipmap</code>): uses coarser octree levels where a ray's
footprint is large.</li>
</ul>
<p><b>Opacity scale</b> (<code>set_control opacity V</code>, 0.1–10): multiplies the opacity per
unit length; larger makes the volume denser. Changing it never rebuilds the sample
volume.</p>`,
  },
  quality: {
    title: 'Quality Settings',
    html: `<p>Trade picture quality for speed (<code>set_quality KEY VALUE</code>):</p>
<ul>
<li><b>Opacity limit</b> (0–1, default 0.90): a ray stops once it is this opaque.</li>
<li><b>Opacity minimum</b> (1–100, default 3): octree cells whose opacity byte is below it are
skipped as empty.</li>
<li><b>Colour comp. error</b> (<code>color_comp_error</code>, 0–1, default 0.05): how far colours
inside an octree cell may differ for the cell to be drawn as one constant block.</li>
</ul>
<p>Each slider runs its command when released; the next render uses it.</p>`,
  },
  tfun: {
    title: 'Transfer Function Editor',
    html: `<p>The transfer function maps data values to colour and opacity. It is a tree: its
leaves are tables (Table, GradTable) and shapes (Block, BoundBox), its inner nodes combine
their children (Sum, SSum, Mask). Each node is a panel; children are nested inside their
parent. A node is named by its path, the list of child indices from the top
(<code>{}</code> the top, <code>{0 1}</code> child 1 of child 0; in a Mask 0 is the mask and 1
the input).</p>
<p>Edits made in a panel are pending (the panel's border turns amber) until you press
<b>Set</b>: Set applies that panel and all its children, sending only what differs from the
session (<code>tfun set_entries</code>, <code>set_weight</code>, <code>set_param</code>,
<code>set_volume</code>), and the next render rebuilds the sample volume. <b>Reset</b> throws
the panel's and its children's pending edits away. Edits of other panels stay pending.</p>
<p><b>Add</b> (on Sum, SSum, and a Mask with an empty slot) appends a default child of the
chosen kind with weight 1 (<code>tfun add</code>), or one read from a file (<code>tfun
add_file</code>). <b>Delete</b> removes the node (<code>tfun delete</code>; at the top, the whole
transfer function). <b>Save…</b> writes the panel's subtree as a <code>.tfn</code> file
(<code>tfun save</code>). The <b>weight</b> of a node is its factor in the parent sum (the top
node has none). <b>New</b> replaces everything by one default node
(<code>tfun new KIND</code>).</p>
<p>A transfer function needs a loaded data volume.</p>`,
  },
  'tfun-Table': {
    title: 'Table',
    html: `<p>A lookup table: the data value (0–255) of the chosen <b>Volume</b> selects one of
256 entries of red, green, blue and opacity (each 0–255).</p>
<p>Pick a <b>Component</b> (R, G, B or A), then click or drag on the graph to draw it: x is the
entry, y the value. As in the original editor the graph has 101 levels, so drawn values are
0, 2, 5, 7, 10, … 253, 255. The bar above shows the table's colour (top) and the colour
weighted by its opacity (bottom). Entries you do not touch keep their values.</p>
<p>Set sends <code>tfun set_entries PATH CHANNEL FIRST V …</code>, one per changed component,
from the first to the last changed entry, and <code>tfun set_volume PATH I</code>.</p>`,
  },
  'tfun-GradTable': {
    title: 'GradTable',
    html: `<p>Like a Table, but the opacity read from the table is scaled by the gradient
magnitude of the data at the voxel, relative to the largest gradient in that volume; the
colour is unchanged. Boundaries between regions stand out and uniform regions fade.
Edited exactly like a Table.</p>`,
  },
  'tfun-Sum': {
    title: 'Sum',
    html: `<p>Adds its children: each child's colour and opacity bytes are multiplied by its
weight and added, saturating at 255 per channel (opacity too). So colour from one child and
opacity from another combine: the BoundBox's red edge over a blue, transparent table entry
shows magenta. Use <b>Add</b> to append a child; each child's weight is in its own panel's
header (<code>tfun set_weight PATH W</code>).</p>`,
  },
  'tfun-SSum': {
    title: 'SSum',
    html: `<p>A "smart sum": the opacity is the union of the children's weighted opacities,
1 − Π(1 − w·a), and the colour an opacity-weighted blend, so colours of overlapping children
do not add up as in a Sum. Keep weights within 0–1. Children and weights as for Sum.</p>`,
  },
  'tfun-Mask': {
    title: 'Mask',
    html: `<p>Two children: the <b>mask</b> (slot 0) and the <b>input</b> (slot 1). The output is
the input's colour with its opacity multiplied by
clamp(mask weight · mask opacity · input weight, 0, 1): the input shows where the mask is
opaque (<code>tfun set_param PATH mask_weight W</code>, <code>input_weight W</code>). A Mask with an
empty slot produces nothing; <b>Add</b> fills the first empty slot.</p>`,
  },
  'tfun-Block': {
    title: 'Block',
    html: `<p>A box-shaped region of constant colour: <b>Min</b> and <b>Max</b> corners as fractions of
the volume's extent (0–1 on each axis; voxel p of n is p/(n−1); a fraction f covers voxel
index trunc(f·n + 0.5)), the <b>Colour</b> as bytes R G B A, and whether the <b>inside</b> of the
box gets the colour (the rest transparent) or the outside
(<code>tfun set_param PATH min FX FY FZ</code>, <code>max …</code>, <code>color R G B A</code>,
<code>inside 1|0</code>).</p>`,
  },
  'tfun-BoundBox': {
    title: 'BoundBox',
    html: `<p>Draws the twelve edges of the data volume's box as opaque voxels: the three edges
at the minimum corner two voxels thick in red (x), green (y) and blue (z), the other nine
one voxel thick in white. It has no parameters.</p>`,
  },
  slices: {
    title: 'Slice Views',
    html: `<p>A slice view shows the transfer function's colour on one plane of the data, straight
from the voxels (no octree, no lighting, no opacity along rays): constant X shows Y across
and Z down, constant Y shows Z across and X down, constant Z shows X across and Y down.</p>
<p>The slider picks the plane, 1 to the number of voxels on that axis (the same index as
<code>save_slice AXIS INDEX FILE</code>). <b>Alpha scaled</b> shows the colour weighted by its
opacity (<code>-alpha_scaled</code>). Open as many views as you like (Slices menu); they are
redrawn whenever the data or the transfer function change, and they use the set transfer
function, not pending edits.</p>`,
  },
  logger: {
    title: 'Logger',
    html: `<p>The live log of the session and of every renderer: each line starts with its
source, like <code>[raycaster 1/1]</code> (caster 1 of 1) or <code>[compositor …]</code>. Choose a
renderer to see its lines only, or type text to filter. <b>follow</b> keeps the newest line
in view. Lines logged before this page opened are not shown.</p>`,
  },
  console: {
    title: 'Tcl Console',
    html: `<p>Type Tcl as at the <code>vfleet</code> prompt: <b>Enter</b> runs the command (a command
with an open brace, bracket or quote continues on the next line), <b>Shift+Enter</b> starts a
new line, <b>↑</b>/<b>↓</b> browse the history. Results print in grey, errors in red, as
tclsh shows them. The console is the same interpreter as scripts and the terminal: it
can do everything (<code>help</code> lists the VFleet commands), so guard the URL's token.</p>`,
  },
  help: {
    title: 'Help',
    html: `<p>Each window's <b>?</b> button opens its help here. Help → Contents lists them all.</p>`,
  },
};
