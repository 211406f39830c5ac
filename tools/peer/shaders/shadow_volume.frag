/* The volumes write only the stencil: colour and depth writes are off. */
void main() {}
