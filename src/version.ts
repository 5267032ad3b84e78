/** The library's version, also written into error messages and checked against model sidecars. */
export const VERSION = '0.1.0';
