// A sofa in OpenSCAD with Customizer parameters: the same names as `sar families`' sofa
// (width, depth, height, cushions, arm_width, ...), and the labels, flags and colours a real
// Customizer design carries besides. Its parameter file sofa.json is written the way
// OpenSCAD's Customizer writes it. tests/test_openscad.py renders both with `openscad -p -P`
// and feeds the same file to `sar catalogue sofa`.

/* [Size] */
// overall width, arm to arm (mm)
width = 2200; // [1800:10:3000]
// overall depth, front of the arms to the back (mm)
depth = 900; // [800:5:1100]
// floor to the top of the back (mm)
height = 850; // [780:5:1000]
// seats side by side
cushions = 3; // [2, 3, 4]

/* [Form] */
arm_width = 160; // [120:200]
arm_height = 600; // [550:620]
seat_height = 440; // [400:480]
foot_height = 100; // [60:150]

/* [Look] */
// name on the price tag
label = "Oslo";
show_legs = true;
// fabric colour (RGB)
colour = [0.55, 0.6, 0.68];

/* [Hidden] */
back_thickness = 160;
gap = 4;

cushion_width = (width - 2 * arm_width - (cushions + 1) * gap) / cushions;

color(colour) {
    for (x = [0, width - arm_width])
        translate([x, 0, foot_height]) cube([arm_width, depth, arm_height - foot_height]);
    translate([0, depth - back_thickness, foot_height]) cube([width, back_thickness, height - foot_height]);
    translate([arm_width, 0, foot_height]) cube([width - 2 * arm_width, depth - back_thickness, seat_height - 130 - foot_height]);
    for (k = [0 : cushions - 1])
        translate([arm_width + gap + k * (cushion_width + gap), 10, seat_height - 130])
            cube([cushion_width, depth - back_thickness - 10 - gap, 130]);
}
// without legs the sofa stands on its base: the overall height stays the same
if (show_legs)
    color("DimGray") for (x = [arm_width / 2, width - arm_width / 2], y = [60, depth - 60])
        translate([x, y, 0]) cylinder(h = foot_height, d1 = 35, d2 = 50, $fn = 24);
else
    translate([0, 0, 0]) cube([width, depth, foot_height]);

echo(width = width, depth = depth, height = height, cushions = cushions, label = label,
     show_legs = show_legs, colour = colour);
