// Words and numbers on the configurator's page.

const UNIT_NAMES = { millimeter: 'mm', millimeters: 'mm', millimetre: 'mm', millimetres: 'mm', mm: 'mm',
  centimeter: 'cm', centimeters: 'cm', centimetre: 'cm', centimetres: 'cm', cm: 'cm',
  meter: 'm', meters: 'm', metre: 'm', metres: 'm', m: 'm', inch: 'in', inches: 'in', in: 'in' };

export function unitLabel(unit) {
  if (!unit) return '';
  return UNIT_NAMES[String(unit).toLowerCase()] ?? String(unit);
}

// four significant digits, no trailing zeros
export function number(value) {
  return String(Number(value.toPrecision(4)));
}

// "seat_height" -> "Seat height"
export function dimensionLabel(name) {
  const words = name.replace(/_/g, ' ');
  return words.charAt(0).toUpperCase() + words.slice(1);
}
