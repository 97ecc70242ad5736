function [fire, transition] = tB_post(transition)
p = get_priority('tB');
priorset('tB', p - 2);
priorset('tA', p + 1);
fire = 1;
